<?xml version="1.0" encoding="UTF-8"?>
<!-- authored by networks/author.py: arms [10.0, 95.0, 185.0, 262.0] deg, lengths [78.0, 82.0, 80.0, 85.0] m -->
<nodes>
    <node id="C" x="0.00" y="0.00" type="right_before_left" radius="6"/>
    <node id="A0" x="76.82" y="13.54" type="priority"/>
    <node id="A1" x="-7.15" y="81.69" type="priority"/>
    <node id="A2" x="-79.70" y="-6.97" type="priority"/>
    <node id="A3" x="-11.83" y="-84.17" type="priority"/>
</nodes>
