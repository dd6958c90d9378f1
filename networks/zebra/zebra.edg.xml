<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="A0_in" from="A0" to="C" numLanes="1" speed="13.89" width="3.2" priority="2" sidewalkWidth="2"/>
    <edge id="A0_out" from="C" to="A0" numLanes="1" speed="13.89" width="3.2" priority="2" sidewalkWidth="2"/>
    <edge id="A1_in" from="A1" to="C" numLanes="1" speed="13.89" width="3.2" priority="1" sidewalkWidth="2"/>
    <edge id="A1_out" from="C" to="A1" numLanes="1" speed="13.89" width="3.2" priority="1" sidewalkWidth="2"/>
    <edge id="A2_in" from="A2" to="C" numLanes="1" speed="13.89" width="3.2" priority="2" sidewalkWidth="2"/>
    <edge id="A2_out" from="C" to="A2" numLanes="1" speed="13.89" width="3.2" priority="2" sidewalkWidth="2"/>
    <edge id="A3_in" from="A3" to="C" numLanes="1" speed="13.89" width="3.2" priority="1" sidewalkWidth="2"/>
    <edge id="A3_out" from="C" to="A3" numLanes="1" speed="13.89" width="3.2" priority="1" sidewalkWidth="2"/>
</edges>
