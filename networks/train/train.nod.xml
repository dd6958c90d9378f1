<?xml version="1.0" encoding="UTF-8"?>
<!-- train junction: arms given by bearing (deg, counter-clockwise from east) and length -->
<nodes>
    <node id="C" x="0.00" y="0.00" type="priority" radius="5"/>
    <node id="E" x="100.00" y="0.00" type="priority"/>
    <node id="N" x="0.00" y="100.00" type="priority"/>
    <node id="W" x="-100.00" y="0.00" type="priority"/>
    <node id="S" x="-0.00" y="-100.00" type="priority"/>
</nodes>
