<?xml version="1.0" encoding="UTF-8"?>
<!-- authored by networks/author.py: arms [8.0, 82.0, 195.0, 268.0] deg, lengths [100.0, 100.0, 100.0, 110.0] m -->
<nodes>
    <node id="C" x="0.00" y="0.00" type="priority" radius="8"/>
    <node id="A0" x="99.03" y="13.92" type="priority"/>
    <node id="A1" x="13.92" y="99.03" type="priority"/>
    <node id="A2" x="-96.59" y="-25.88" type="priority"/>
    <node id="A3" x="-3.84" y="-109.93" type="priority"/>
</nodes>
