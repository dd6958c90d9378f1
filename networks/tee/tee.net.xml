<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T22:27:33.110218+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/tee/tee.nod.xml"/>
        <edge-files value="/work/main/networks/tee/tee.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/tee/tee.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-100.00,-100.00,100.00,0.00" origBoundary="-100.00,-100.00,100.00,0.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="13.89" length="18.40" width="3.20" shape="9.20,1.60 -9.20,1.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="8.83" length="4.65" width="3.20" shape="9.20,1.60 6.33,1.38 4.62,0.91"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.83" length="12.85" width="3.20" shape="4.62,0.91 3.91,0.72 1.93,-0.38 0.38,-1.93 -0.72,-3.91 -1.38,-6.33 -1.60,-9.20"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="7.49" length="12.31" width="3.20" shape="1.60,-9.20 1.76,-7.18 2.22,-5.48 3.00,-4.08 4.08,-3.00 5.48,-2.22 7.18,-1.76 9.20,-1.60"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="8.83" length="17.49" width="3.20" shape="1.60,-9.20 1.38,-6.33 0.72,-3.91 -0.38,-1.93 -1.93,-0.38 -3.91,0.72 -6.33,1.38 -9.20,1.60"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="7.49" length="12.31" width="3.20" shape="-9.20,-1.60 -7.18,-1.76 -5.48,-2.22 -4.08,-3.00 -3.00,-4.08 -2.22,-5.48 -1.76,-7.18 -1.60,-9.20"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="13.89" length="18.40" width="3.20" shape="-9.20,-1.60 9.20,-1.60"/>
    </edge>

    <edge id="A0_in" from="A0" to="C" priority="2">
        <lane id="A0_in_0" index="0" speed="13.89" length="90.80" width="3.20" shape="100.00,1.60 9.20,1.60"/>
    </edge>
    <edge id="A0_out" from="C" to="A0" priority="2">
        <lane id="A0_out_0" index="0" speed="13.89" length="90.80" width="3.20" shape="9.20,-1.60 100.00,-1.60"/>
    </edge>
    <edge id="A1_in" from="A1" to="C" priority="2">
        <lane id="A1_in_0" index="0" speed="13.89" length="90.80" width="3.20" shape="-100.00,-1.60 -9.20,-1.60"/>
    </edge>
    <edge id="A1_out" from="C" to="A1" priority="2">
        <lane id="A1_out_0" index="0" speed="13.89" length="90.80" width="3.20" shape="-9.20,1.60 -100.00,1.60"/>
    </edge>
    <edge id="A2_in" from="A2" to="C" priority="1">
        <lane id="A2_in_0" index="0" speed="13.89" length="90.80" width="3.20" shape="1.60,-100.00 1.60,-9.20"/>
    </edge>
    <edge id="A2_out" from="C" to="A2" priority="1">
        <lane id="A2_out_0" index="0" speed="13.89" length="90.80" width="3.20" shape="-1.60,-9.20 -1.60,-100.00"/>
    </edge>

    <junction id="A0" type="dead_end" x="100.00" y="0.00" incLanes="A0_out_0" intLanes="" shape="100.00,0.00 100.00,-3.20 100.00,0.00"/>
    <junction id="A1" type="dead_end" x="-100.00" y="0.00" incLanes="A1_out_0" intLanes="" shape="-100.00,0.00 -100.00,3.20 -100.00,0.00"/>
    <junction id="A2" type="dead_end" x="0.00" y="-100.00" incLanes="A2_out_0" intLanes="" shape="0.00,-100.00 -3.20,-100.00 0.00,-100.00"/>
    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="A0_in_0 A2_in_0 A1_in_0" intLanes=":C_0_0 :C_6_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0" shape="9.20,3.20 9.20,-3.20 5.87,-3.87 4.70,-4.70 3.87,-5.87 3.37,-7.37 3.20,-9.20 -3.20,-9.20 -3.87,-5.87 -4.70,-4.70 -5.87,-3.87 -7.37,-3.37 -9.20,-3.20 -9.20,3.20" radius="6.00">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>

    <junction id=":C_6_0" type="internal" x="4.62" y="0.91" incLanes=":C_1_0 A1_in_0" intLanes=":C_3_0 :C_4_0 :C_5_0"/>

    <connection from="A0_in" to="A1_out" fromLane="0" toLane="0" via=":C_0_0" dir="s" state="M"/>
    <connection from="A0_in" to="A2_out" fromLane="0" toLane="0" via=":C_1_0" dir="l" state="m"/>
    <connection from="A1_in" to="A2_out" fromLane="0" toLane="0" via=":C_4_0" dir="r" state="M"/>
    <connection from="A1_in" to="A0_out" fromLane="0" toLane="0" via=":C_5_0" dir="s" state="M"/>
    <connection from="A2_in" to="A0_out" fromLane="0" toLane="0" via=":C_2_0" dir="r" state="m"/>
    <connection from="A2_in" to="A1_out" fromLane="0" toLane="0" via=":C_3_0" dir="l" state="m"/>

    <connection from=":C_0" to="A1_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_1" to="A2_out" fromLane="0" toLane="0" via=":C_6_0" dir="l" state="m"/>
    <connection from=":C_6" to="A2_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_2" to="A0_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_3" to="A1_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_4" to="A2_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_5" to="A0_out" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
