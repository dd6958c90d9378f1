<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <crossing node="C" edges="A0_in A0_out" priority="true"/>
    <crossing node="C" edges="A1_in A1_out" priority="true"/>
    <crossing node="C" edges="A2_in A2_out" priority="true"/>
    <crossing node="C" edges="A3_in A3_out" priority="true"/>
</connections>
