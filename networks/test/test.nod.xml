<?xml version="1.0" encoding="UTF-8"?>
<!-- test junction: arms given by bearing (deg, counter-clockwise from east) and length -->
<nodes>
    <node id="C" x="0.00" y="0.00" type="priority" radius="8"/>
    <node id="E" x="99.03" y="13.92" type="priority"/>
    <node id="N" x="13.92" y="99.03" type="priority"/>
    <node id="W" x="-96.59" y="-25.88" type="priority"/>
    <node id="S" x="-3.84" y="-109.93" type="priority"/>
</nodes>
