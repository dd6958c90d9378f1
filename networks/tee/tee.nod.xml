<?xml version="1.0" encoding="UTF-8"?>
<!-- authored by networks/author.py: arms [0.0, 180.0, 270.0] deg, lengths [100.0, 100.0, 100.0] m -->
<nodes>
    <node id="C" x="0.00" y="0.00" type="priority" radius="6"/>
    <node id="A0" x="100.00" y="0.00" type="priority"/>
    <node id="A1" x="-100.00" y="0.00" type="priority"/>
    <node id="A2" x="-0.00" y="-100.00" type="priority"/>
</nodes>
