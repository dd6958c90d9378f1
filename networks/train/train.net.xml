<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T18:30:20.153882+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/train/train.nod.xml"/>
        <edge-files value="/work/main/networks/train/train.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/train/train.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
        <junctions.internal-link-detail value="8"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" junctionLinkDetail="8" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-100.00,-100.00,100.00,100.00" origBoundary="-100.00,-100.00,100.00,100.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.12" length="10.93" width="3.50" shape="-1.75,8.50 -1.89,6.71 -2.30,5.19 -2.99,3.95 -3.95,2.99 -5.19,2.30 -6.71,1.89 -8.50,1.75"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="17.00" width="3.50" shape="-1.75,8.50 -1.75,-8.50"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="8.64" length="16.60" width="3.50" shape="-1.75,8.50 -1.54,5.78 -0.91,3.48 0.13,1.60 1.60,0.13 3.48,-0.91 5.78,-1.54 8.50,-1.75"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="7.12" length="10.93" width="3.50" shape="8.50,1.75 6.71,1.89 5.19,2.30 3.95,2.99 2.99,3.95 2.30,5.19 1.89,6.71 1.75,8.50"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="17.00" width="3.50" shape="8.50,1.75 -8.50,1.75"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="8.64" length="4.98" width="3.50" shape="8.50,1.75 5.78,1.54 3.60,0.95"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="8.64" length="11.62" width="3.50" shape="3.60,0.95 3.48,0.91 1.60,-0.13 0.13,-1.60 -0.91,-3.48 -1.54,-5.78 -1.75,-8.50"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="7.12" length="10.93" width="3.50" shape="1.75,-8.50 1.89,-6.71 2.30,-5.19 2.99,-3.95 3.95,-2.99 5.19,-2.30 6.71,-1.89 8.50,-1.75"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="13.89" length="17.00" width="3.50" shape="1.75,-8.50 1.75,8.50"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="8.64" length="16.60" width="3.50" shape="1.75,-8.50 1.54,-5.78 0.91,-3.48 -0.13,-1.60 -1.60,-0.13 -3.48,0.91 -5.78,1.54 -8.50,1.75"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="7.12" length="10.93" width="3.50" shape="-8.50,-1.75 -6.71,-1.89 -5.19,-2.30 -3.95,-2.99 -2.99,-3.95 -2.30,-5.19 -1.89,-6.71 -1.75,-8.50"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="17.00" width="3.50" shape="-8.50,-1.75 8.50,-1.75"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="8.64" length="4.98" width="3.50" shape="-8.50,-1.75 -5.78,-1.54 -3.60,-0.95"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="8.64" length="11.62" width="3.50" shape="-3.60,-0.95 -3.48,-0.91 -1.60,0.13 -0.13,1.60 0.91,3.48 1.54,5.78 1.75,8.50"/>
    </edge>

    <edge id="E_in" from="E" to="C" priority="2">
        <lane id="E_in_0" index="0" speed="13.89" length="91.50" width="3.50" shape="100.00,1.75 8.50,1.75"/>
    </edge>
    <edge id="E_out" from="C" to="E" priority="2">
        <lane id="E_out_0" index="0" speed="13.89" length="91.50" width="3.50" shape="8.50,-1.75 100.00,-1.75"/>
    </edge>
    <edge id="N_in" from="N" to="C" priority="1">
        <lane id="N_in_0" index="0" speed="13.89" length="91.50" width="3.50" shape="-1.75,100.00 -1.75,8.50"/>
    </edge>
    <edge id="N_out" from="C" to="N" priority="1">
        <lane id="N_out_0" index="0" speed="13.89" length="91.50" width="3.50" shape="1.75,8.50 1.75,100.00"/>
    </edge>
    <edge id="S_in" from="S" to="C" priority="1">
        <lane id="S_in_0" index="0" speed="13.89" length="91.50" width="3.50" shape="1.75,-100.00 1.75,-8.50"/>
    </edge>
    <edge id="S_out" from="C" to="S" priority="1">
        <lane id="S_out_0" index="0" speed="13.89" length="91.50" width="3.50" shape="-1.75,-8.50 -1.75,-100.00"/>
    </edge>
    <edge id="W_in" from="W" to="C" priority="2">
        <lane id="W_in_0" index="0" speed="13.89" length="91.50" width="3.50" shape="-100.00,-1.75 -8.50,-1.75"/>
    </edge>
    <edge id="W_out" from="C" to="W" priority="2">
        <lane id="W_out_0" index="0" speed="13.89" length="91.50" width="3.50" shape="-8.50,1.75 -100.00,1.75"/>
    </edge>

    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="N_in_0 E_in_0 S_in_0 W_in_0" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_12_0 :C_6_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_13_0" shape="-3.50,8.50 3.50,8.50 4.06,5.72 4.75,4.75 5.72,4.06 6.97,3.64 8.50,3.50 8.50,-3.50 5.72,-4.06 4.75,-4.75 4.06,-5.72 3.64,-6.97 3.50,-8.50 -3.50,-8.50 -4.06,-5.72 -4.75,-4.75 -5.72,-4.06 -6.97,-3.64 -8.50,-3.50 -8.50,3.50 -5.72,4.06 -4.75,4.75 -4.06,5.72 -3.64,6.97" radius="5.00">
        <request index="0"  response="000000010000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000110000" foes="111100110000" cont="0"/>
        <request index="2"  response="110111110000" foes="110111110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000000" foes="100110000111" cont="0"/>
        <request index="5"  response="111000000000" foes="111110000110" cont="1"/>
        <request index="6"  response="010000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="110000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="110000110011" foes="110000110111" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000000000000" foes="000111100110" cont="0"/>
        <request index="11" response="000000011000" foes="000110111110" cont="1"/>
    </junction>
    <junction id="E" type="dead_end" x="100.00" y="0.00" incLanes="E_out_0" intLanes="" shape="100.00,0.00 100.00,-3.50 100.00,0.00"/>
    <junction id="N" type="dead_end" x="0.00" y="100.00" incLanes="N_out_0" intLanes="" shape="0.00,100.00 3.50,100.00 0.00,100.00"/>
    <junction id="S" type="dead_end" x="0.00" y="-100.00" incLanes="S_out_0" intLanes="" shape="0.00,-100.00 -3.50,-100.00 0.00,-100.00"/>
    <junction id="W" type="dead_end" x="-100.00" y="0.00" incLanes="W_out_0" intLanes="" shape="-100.00,0.00 -100.00,3.50 -100.00,0.00"/>

    <junction id=":C_12_0" type="internal" x="3.60" y="0.95" incLanes=":C_5_0 W_in_0" intLanes=":C_1_0 :C_2_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0"/>
    <junction id=":C_13_0" type="internal" x="-3.60" y="-0.95" incLanes=":C_11_0 E_in_0" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_7_0 :C_8_0"/>

    <connection from="E_in" to="N_out" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="M"/>
    <connection from="E_in" to="W_out" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="M"/>
    <connection from="E_in" to="S_out" fromLane="0" toLane="0" via=":C_5_0" dir="l" state="m"/>
    <connection from="N_in" to="W_out" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="m"/>
    <connection from="N_in" to="S_out" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="m"/>
    <connection from="N_in" to="E_out" fromLane="0" toLane="0" via=":C_2_0" dir="l" state="m"/>
    <connection from="S_in" to="E_out" fromLane="0" toLane="0" via=":C_6_0" dir="r" state="m"/>
    <connection from="S_in" to="N_out" fromLane="0" toLane="0" via=":C_7_0" dir="s" state="m"/>
    <connection from="S_in" to="W_out" fromLane="0" toLane="0" via=":C_8_0" dir="l" state="m"/>
    <connection from="W_in" to="S_out" fromLane="0" toLane="0" via=":C_9_0" dir="r" state="M"/>
    <connection from="W_in" to="E_out" fromLane="0" toLane="0" via=":C_10_0" dir="s" state="M"/>
    <connection from="W_in" to="N_out" fromLane="0" toLane="0" via=":C_11_0" dir="l" state="m"/>

    <connection from=":C_0" to="W_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="S_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="E_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_3" to="N_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="W_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="S_out" fromLane="0" toLane="0" via=":C_12_0" dir="l" state="m"/>
    <connection from=":C_12" to="S_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_6" to="E_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_7" to="N_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_8" to="W_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_9" to="S_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_10" to="E_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="N_out" fromLane="0" toLane="0" via=":C_13_0" dir="l" state="m"/>
    <connection from=":C_13" to="N_out" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
