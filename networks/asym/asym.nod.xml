<?xml version="1.0" encoding="UTF-8"?>
<!-- authored by networks/author.py: arms [0.0, 88.0, 180.0, 274.0] deg, lengths [100.0, 100.0, 100.0, 100.0] m -->
<nodes>
    <node id="C" x="0.00" y="0.00" type="priority" radius="6"/>
    <node id="A0" x="100.00" y="0.00" type="priority"/>
    <node id="A1" x="3.49" y="99.94" type="priority"/>
    <node id="A2" x="-100.00" y="0.00" type="priority"/>
    <node id="A3" x="6.98" y="-99.76" type="priority"/>
</nodes>
