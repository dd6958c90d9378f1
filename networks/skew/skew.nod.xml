<?xml version="1.0" encoding="UTF-8"?>
<!-- authored by networks/author.py: arms [15.0, 100.0, 195.0, 250.0] deg, lengths [100.0, 90.0, 115.0, 120.0] m -->
<nodes>
    <node id="C" x="0.00" y="0.00" type="priority" radius="7"/>
    <node id="A0" x="96.59" y="25.88" type="priority"/>
    <node id="A1" x="-15.63" y="88.63" type="priority"/>
    <node id="A2" x="-111.08" y="-29.76" type="priority"/>
    <node id="A3" x="-41.04" y="-112.76" type="priority"/>
</nodes>
