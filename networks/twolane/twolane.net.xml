<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T22:27:32.336446+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/twolane/twolane.nod.xml"/>
        <edge-files value="/work/main/networks/twolane/twolane.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/twolane/twolane.net.xml"/>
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
        <lane id=":C_0_0" index="0" speed="8.35" length="15.55" width="3.20" shape="-4.80,14.40 -5.00,11.85 -5.58,9.70 -6.56,7.93 -7.93,6.56 -9.70,5.58 -11.85,5.00 -14.40,4.80"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="28.80" width="3.20" shape="-4.80,14.40 -4.80,-14.40"/>
        <lane id=":C_1_1" index="1" speed="13.89" length="28.80" width="3.20" shape="-1.60,14.40 -1.60,-14.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="10.64" length="25.92" width="3.20" shape="-1.60,14.40 -1.27,10.16 -0.29,6.56 1.34,3.62 3.62,1.34 6.56,-0.29 10.16,-1.27 14.40,-1.60"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="8.35" length="15.55" width="3.20" shape="14.40,4.80 11.85,5.00 9.70,5.58 7.93,6.56 6.56,7.93 5.58,9.70 5.00,11.85 4.80,14.40"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="13.89" length="28.80" width="3.20" shape="14.40,4.80 -14.40,4.80"/>
        <lane id=":C_5_1" index="1" speed="13.89" length="28.80" width="3.20" shape="14.40,1.60 -14.40,1.60"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="10.64" length="5.63" width="3.20" shape="14.40,1.60 10.16,1.27 8.83,0.91"/>
    </edge>
    <edge id=":C_16" function="internal">
        <lane id=":C_16_0" index="0" speed="10.64" length="20.29" width="3.20" shape="8.83,0.91 6.56,0.29 3.62,-1.34 1.34,-3.62 -0.29,-6.56 -1.27,-10.16 -1.60,-14.40"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="8.35" length="15.55" width="3.20" shape="4.80,-14.40 5.00,-11.85 5.58,-9.70 6.56,-7.93 7.93,-6.56 9.70,-5.58 11.85,-5.00 14.40,-4.80"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="13.89" length="28.80" width="3.20" shape="4.80,-14.40 4.80,14.40"/>
        <lane id=":C_9_1" index="1" speed="13.89" length="28.80" width="3.20" shape="1.60,-14.40 1.60,14.40"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="10.64" length="25.92" width="3.20" shape="1.60,-14.40 1.27,-10.16 0.29,-6.56 -1.34,-3.62 -3.62,-1.34 -6.56,0.29 -10.16,1.27 -14.40,1.60"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="8.35" length="15.55" width="3.20" shape="-14.40,-4.80 -11.85,-5.00 -9.70,-5.58 -7.93,-6.56 -6.56,-7.93 -5.58,-9.70 -5.00,-11.85 -4.80,-14.40"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="13.89" length="28.80" width="3.20" shape="-14.40,-4.80 14.40,-4.80"/>
        <lane id=":C_13_1" index="1" speed="13.89" length="28.80" width="3.20" shape="-14.40,-1.60 14.40,-1.60"/>
    </edge>
    <edge id=":C_15" function="internal">
        <lane id=":C_15_0" index="0" speed="10.64" length="5.63" width="3.20" shape="-14.40,-1.60 -10.16,-1.27 -8.83,-0.91"/>
    </edge>
    <edge id=":C_17" function="internal">
        <lane id=":C_17_0" index="0" speed="10.64" length="20.29" width="3.20" shape="-8.83,-0.91 -6.56,-0.29 -3.62,1.34 -1.34,3.62 0.29,6.56 1.27,10.16 1.60,14.40"/>
    </edge>

    <edge id="A0_in" from="A0" to="C" priority="2">
        <lane id="A0_in_0" index="0" speed="13.89" length="85.60" width="3.20" shape="100.00,4.80 14.40,4.80"/>
        <lane id="A0_in_1" index="1" speed="13.89" length="85.60" width="3.20" shape="100.00,1.60 14.40,1.60"/>
    </edge>
    <edge id="A0_out" from="C" to="A0" priority="2">
        <lane id="A0_out_0" index="0" speed="13.89" length="85.60" width="3.20" shape="14.40,-4.80 100.00,-4.80"/>
        <lane id="A0_out_1" index="1" speed="13.89" length="85.60" width="3.20" shape="14.40,-1.60 100.00,-1.60"/>
    </edge>
    <edge id="A1_in" from="A1" to="C" priority="1">
        <lane id="A1_in_0" index="0" speed="13.89" length="85.60" width="3.20" shape="-4.80,100.00 -4.80,14.40"/>
        <lane id="A1_in_1" index="1" speed="13.89" length="85.60" width="3.20" shape="-1.60,100.00 -1.60,14.40"/>
    </edge>
    <edge id="A1_out" from="C" to="A1" priority="1">
        <lane id="A1_out_0" index="0" speed="13.89" length="85.60" width="3.20" shape="4.80,14.40 4.80,100.00"/>
        <lane id="A1_out_1" index="1" speed="13.89" length="85.60" width="3.20" shape="1.60,14.40 1.60,100.00"/>
    </edge>
    <edge id="A2_in" from="A2" to="C" priority="2">
        <lane id="A2_in_0" index="0" speed="13.89" length="85.60" width="3.20" shape="-100.00,-4.80 -14.40,-4.80"/>
        <lane id="A2_in_1" index="1" speed="13.89" length="85.60" width="3.20" shape="-100.00,-1.60 -14.40,-1.60"/>
    </edge>
    <edge id="A2_out" from="C" to="A2" priority="2">
        <lane id="A2_out_0" index="0" speed="13.89" length="85.60" width="3.20" shape="-14.40,4.80 -100.00,4.80"/>
        <lane id="A2_out_1" index="1" speed="13.89" length="85.60" width="3.20" shape="-14.40,1.60 -100.00,1.60"/>
    </edge>
    <edge id="A3_in" from="A3" to="C" priority="1">
        <lane id="A3_in_0" index="0" speed="13.89" length="85.60" width="3.20" shape="4.80,-100.00 4.80,-14.40"/>
        <lane id="A3_in_1" index="1" speed="13.89" length="85.60" width="3.20" shape="1.60,-100.00 1.60,-14.40"/>
    </edge>
    <edge id="A3_out" from="C" to="A3" priority="1">
        <lane id="A3_out_0" index="0" speed="13.89" length="85.60" width="3.20" shape="-4.80,-14.40 -4.80,-100.00"/>
        <lane id="A3_out_1" index="1" speed="13.89" length="85.60" width="3.20" shape="-1.60,-14.40 -1.60,-100.00"/>
    </edge>

    <junction id="A0" type="dead_end" x="100.00" y="0.00" incLanes="A0_out_0 A0_out_1" intLanes="" shape="100.00,0.00 100.00,-6.40 100.00,0.00"/>
    <junction id="A1" type="dead_end" x="0.00" y="100.00" incLanes="A1_out_0 A1_out_1" intLanes="" shape="0.00,100.00 6.40,100.00 0.00,100.00"/>
    <junction id="A2" type="dead_end" x="-100.00" y="0.00" incLanes="A2_out_0 A2_out_1" intLanes="" shape="-100.00,0.00 -100.00,6.40 -100.00,0.00"/>
    <junction id="A3" type="dead_end" x="0.00" y="-100.00" incLanes="A3_out_0 A3_out_1" intLanes="" shape="0.00,-100.00 -6.40,-100.00 0.00,-100.00"/>
    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="A1_in_0 A1_in_1 A0_in_0 A0_in_1 A3_in_0 A3_in_1 A2_in_0 A2_in_1" intLanes=":C_0_0 :C_1_0 :C_1_1 :C_3_0 :C_4_0 :C_5_0 :C_5_1 :C_16_0 :C_8_0 :C_9_0 :C_9_1 :C_11_0 :C_12_0 :C_13_0 :C_13_1 :C_17_0" shape="-6.40,14.40 6.40,14.40 6.62,11.96 7.29,9.96 8.40,8.40 9.96,7.29 11.96,6.62 14.40,6.40 14.40,-6.40 11.96,-6.62 9.96,-7.29 8.40,-8.40 7.29,-9.96 6.62,-11.96 6.40,-14.40 -6.40,-14.40 -6.62,-11.96 -7.29,-9.96 -8.40,-8.40 -9.96,-7.29 -11.96,-6.62 -14.40,-6.40 -14.40,6.40 -11.96,6.62 -9.96,7.29 -8.40,8.40 -7.29,9.96 -6.62,11.96" radius="8.00">
        <request index="0"  response="0000000001100000" foes="0000000001100000" cont="0"/>
        <request index="1"  response="1111000011100000" foes="1111100011100000" cont="0"/>
        <request index="2"  response="1111000011100000" foes="1111100011100000" cont="0"/>
        <request index="3"  response="1110011011100000" foes="1110011011100000" cont="0"/>
        <request index="4"  response="0000000000000000" foes="0000011000000000" cont="0"/>
        <request index="5"  response="0000000000000000" foes="1000111000001111" cont="0"/>
        <request index="6"  response="0000000000000000" foes="1000111000001111" cont="0"/>
        <request index="7"  response="0110000000000000" foes="0110111000001110" cont="1"/>
        <request index="8"  response="0110000000000000" foes="0110000000000000" cont="0"/>
        <request index="9"  response="1110000011110000" foes="1110000011111000" cont="0"/>
        <request index="10" response="1110000011110000" foes="1110000011111000" cont="0"/>
        <request index="11" response="1110000011100110" foes="1110000011100110" cont="0"/>
        <request index="12" response="0000000000000000" foes="0000000000000110" cont="0"/>
        <request index="13" response="0000000000000000" foes="0000111110001110" cont="0"/>
        <request index="14" response="0000000000000000" foes="0000111110001110" cont="0"/>
        <request index="15" response="0000000001100000" foes="0000111001101110" cont="1"/>
    </junction>

    <junction id=":C_16_0" type="internal" x="8.83" y="0.91" incLanes=":C_7_0 A2_in_0 A2_in_1" intLanes=":C_1_0 :C_1_1 :C_3_0 :C_9_0 :C_9_1 :C_11_0 :C_12_0 :C_13_0 :C_13_1"/>
    <junction id=":C_17_0" type="internal" x="-8.83" y="-0.91" incLanes=":C_15_0 A0_in_0 A0_in_1" intLanes=":C_1_0 :C_1_1 :C_3_0 :C_4_0 :C_5_0 :C_5_1 :C_9_0 :C_9_1 :C_11_0"/>

    <connection from="A0_in" to="A1_out" fromLane="0" toLane="0" via=":C_4_0" dir="r" state="M"/>
    <connection from="A0_in" to="A2_out" fromLane="0" toLane="0" via=":C_5_0" dir="s" state="M"/>
    <connection from="A0_in" to="A2_out" fromLane="1" toLane="1" via=":C_5_1" dir="s" state="M"/>
    <connection from="A0_in" to="A3_out" fromLane="1" toLane="1" via=":C_7_0" dir="l" state="m"/>
    <connection from="A1_in" to="A2_out" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="m"/>
    <connection from="A1_in" to="A3_out" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="m"/>
    <connection from="A1_in" to="A3_out" fromLane="1" toLane="1" via=":C_1_1" dir="s" state="m"/>
    <connection from="A1_in" to="A0_out" fromLane="1" toLane="1" via=":C_3_0" dir="l" state="m"/>
    <connection from="A2_in" to="A3_out" fromLane="0" toLane="0" via=":C_12_0" dir="r" state="M"/>
    <connection from="A2_in" to="A0_out" fromLane="0" toLane="0" via=":C_13_0" dir="s" state="M"/>
    <connection from="A2_in" to="A0_out" fromLane="1" toLane="1" via=":C_13_1" dir="s" state="M"/>
    <connection from="A2_in" to="A1_out" fromLane="1" toLane="1" via=":C_15_0" dir="l" state="m"/>
    <connection from="A3_in" to="A0_out" fromLane="0" toLane="0" via=":C_8_0" dir="r" state="m"/>
    <connection from="A3_in" to="A1_out" fromLane="0" toLane="0" via=":C_9_0" dir="s" state="m"/>
    <connection from="A3_in" to="A1_out" fromLane="1" toLane="1" via=":C_9_1" dir="s" state="m"/>
    <connection from="A3_in" to="A2_out" fromLane="1" toLane="1" via=":C_11_0" dir="l" state="m"/>

    <connection from=":C_0" to="A2_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="A3_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_1" to="A3_out" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_3" to="A0_out" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_4" to="A1_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_5" to="A2_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="A2_out" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_7" to="A3_out" fromLane="0" toLane="1" via=":C_16_0" dir="l" state="m"/>
    <connection from=":C_16" to="A3_out" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_8" to="A0_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_9" to="A1_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_9" to="A1_out" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_11" to="A2_out" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_12" to="A3_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_13" to="A0_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_13" to="A0_out" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_15" to="A1_out" fromLane="0" toLane="1" via=":C_17_0" dir="l" state="m"/>
    <connection from=":C_17" to="A1_out" fromLane="0" toLane="1" dir="l" state="M"/>

</net>
