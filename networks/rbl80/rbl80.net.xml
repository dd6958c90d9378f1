<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T22:27:31.723488+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/rbl80/rbl80.nod.xml"/>
        <edge-files value="/work/main/networks/rbl80/rbl80.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/rbl80/rbl80.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-79.70,-84.17,76.82,81.69" origBoundary="-79.70,-84.17,76.82,81.69" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.26" length="12.25" width="3.20" shape="9.07,3.22 7.03,3.02 5.28,3.19 3.81,3.74 2.62,4.65 1.72,5.93 1.10,7.58 0.77,9.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="19.36" width="3.20" shape="9.07,3.22 -10.12,0.72"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="10.49" length="19.09" width="3.20" shape="9.07,3.22 6.25,2.51 3.80,1.41 1.72,-0.06 -0.00,-1.90 -1.36,-4.13 -2.35,-6.73 -2.98,-9.70"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="9.35" length="15.03" width="3.20" shape="0.19,-10.15 0.68,-7.79 1.46,-5.73 2.53,-3.97 3.87,-2.51 5.51,-1.35 7.42,-0.49 9.63,0.07"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="19.78" width="3.20" shape="0.19,-10.15 0.46,-7.76 0.68,-4.94 0.85,-1.87 0.94,1.29 0.96,4.37 0.91,7.19 0.77,9.60"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="8.35" length="18.25" width="3.20" shape="0.19,-10.15 0.39,-7.01 0.03,-4.40 -0.88,-2.31 -2.36,-0.76 -4.39,0.26 -6.98,0.76 -10.12,0.72"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="6.92" length="12.15" width="3.20" shape="-9.85,-2.47 -7.75,-2.44 -6.03,-2.77 -4.68,-3.45 -3.69,-4.49 -3.08,-5.87 -2.85,-7.61 -2.98,-9.70"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="13.89" length="19.64" width="3.20" shape="-9.85,-2.47 9.63,0.07"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="9.04" length="18.40" width="3.20" shape="-9.85,-2.47 -6.79,-1.97 -4.25,-1.07 -2.23,0.24 -0.71,1.97 0.29,4.10 0.79,6.64 0.77,9.60"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="7.74" length="13.22" width="3.20" shape="-2.42,9.32 -2.41,7.22 -2.77,5.41 -3.50,3.89 -4.60,2.66 -6.07,1.72 -7.91,1.08 -10.12,0.72"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="19.05" width="3.20" shape="-2.42,9.32 -2.28,6.95 -2.22,4.23 -2.24,1.30 -2.33,-1.71 -2.49,-4.64 -2.71,-7.35 -2.98,-9.70"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="8.63" length="17.77" width="3.20" shape="-2.42,9.32 -1.94,6.39 -1.04,3.99 0.27,2.14 1.99,0.81 4.12,0.03 6.67,-0.22 9.63,0.07"/>
    </edge>

    <edge id="A0_in" from="A0" to="C" priority="2">
        <lane id="A0_in_0" index="0" speed="13.89" length="68.51" width="3.20" shape="76.54,15.12 9.07,3.22"/>
    </edge>
    <edge id="A0_out" from="C" to="A0" priority="2">
        <lane id="A0_out_0" index="0" speed="13.89" length="68.51" width="3.20" shape="9.63,0.07 77.10,11.96"/>
    </edge>
    <edge id="A1_in" from="A1" to="C" priority="1">
        <lane id="A1_in_0" index="0" speed="13.89" length="72.51" width="3.20" shape="-8.74,81.55 -2.42,9.32"/>
    </edge>
    <edge id="A1_out" from="C" to="A1" priority="1">
        <lane id="A1_out_0" index="0" speed="13.89" length="72.51" width="3.20" shape="0.77,9.60 -5.56,81.83"/>
    </edge>
    <edge id="A2_in" from="A2" to="C" priority="2">
        <lane id="A2_in_0" index="0" speed="13.89" length="69.98" width="3.20" shape="-79.56,-8.56 -9.85,-2.47"/>
    </edge>
    <edge id="A2_out" from="C" to="A2" priority="2">
        <lane id="A2_out_0" index="0" speed="13.89" length="69.98" width="3.20" shape="-10.12,0.72 -79.84,-5.38"/>
    </edge>
    <edge id="A3_in" from="A3" to="C" priority="1">
        <lane id="A3_in_0" index="0" speed="13.89" length="74.97" width="3.20" shape="-10.25,-84.39 0.19,-10.15"/>
    </edge>
    <edge id="A3_out" from="C" to="A3" priority="1">
        <lane id="A3_out_0" index="0" speed="13.89" length="74.97" width="3.20" shape="-2.98,-9.70 -13.41,-83.95"/>
    </edge>

    <junction id="A0" type="dead_end" x="76.82" y="13.54" incLanes="A0_out_0" intLanes="" shape="76.82,13.54 77.38,10.39 76.82,13.54"/>
    <junction id="A1" type="dead_end" x="-7.15" y="81.69" incLanes="A1_out_0" intLanes="" shape="-7.15,81.69 -3.96,81.97 -7.15,81.69"/>
    <junction id="A2" type="dead_end" x="-79.70" y="-6.97" incLanes="A2_out_0" intLanes="" shape="-79.70,-6.97 -79.98,-3.78 -79.70,-6.97"/>
    <junction id="A3" type="dead_end" x="-11.83" y="-84.17" incLanes="A3_out_0" intLanes="" shape="-11.83,-84.17 -15.00,-83.72 -11.83,-84.17"/>
    <junction id="C" type="right_before_left" x="0.00" y="0.00" incLanes="A0_in_0 A3_in_0 A2_in_0 A1_in_0" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0 :C_6_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0" shape="8.79,4.80 9.90,-1.50 7.72,-2.10 5.86,-3.04 4.34,-4.34 3.15,-6.00 2.30,-8.01 1.77,-10.37 -4.56,-9.48 -4.76,-6.24 -5.43,-5.15 -6.48,-4.43 -7.90,-4.07 -9.71,-4.06 -10.26,2.31 -8.20,2.67 -6.55,3.34 -5.30,4.33 -4.47,5.63 -4.04,7.25 -4.02,9.18 2.36,9.73 3.31,6.53 4.23,5.51 5.45,4.88 6.97,4.65" radius="6.00">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="110011000000" foes="110011110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011000000110" foes="011110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000110011" foes="110000110011" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000111000000" foes="000111100110" cont="0"/>
        <request index="11" response="000110011000" foes="000110011110" cont="0"/>
    </junction>

    <connection from="A0_in" to="A1_out" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="M"/>
    <connection from="A0_in" to="A2_out" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="="/>
    <connection from="A0_in" to="A3_out" fromLane="0" toLane="0" via=":C_2_0" dir="l" state="="/>
    <connection from="A1_in" to="A2_out" fromLane="0" toLane="0" via=":C_9_0" dir="r" state="M"/>
    <connection from="A1_in" to="A3_out" fromLane="0" toLane="0" via=":C_10_0" dir="s" state="="/>
    <connection from="A1_in" to="A0_out" fromLane="0" toLane="0" via=":C_11_0" dir="l" state="="/>
    <connection from="A2_in" to="A3_out" fromLane="0" toLane="0" via=":C_6_0" dir="r" state="M"/>
    <connection from="A2_in" to="A0_out" fromLane="0" toLane="0" via=":C_7_0" dir="s" state="="/>
    <connection from="A2_in" to="A1_out" fromLane="0" toLane="0" via=":C_8_0" dir="l" state="="/>
    <connection from="A3_in" to="A0_out" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="M"/>
    <connection from="A3_in" to="A1_out" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="="/>
    <connection from="A3_in" to="A2_out" fromLane="0" toLane="0" via=":C_5_0" dir="l" state="="/>

    <connection from=":C_0" to="A1_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="A2_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="A3_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_3" to="A0_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="A1_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="A2_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_6" to="A3_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_7" to="A0_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_8" to="A1_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_9" to="A2_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_10" to="A3_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="A0_out" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
