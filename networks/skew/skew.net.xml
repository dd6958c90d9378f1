<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T19:32:43.738204+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/skew/skew.nod.xml"/>
        <edge-files value="/work/main/networks/skew/skew.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/skew/skew.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-111.08,-112.76,96.59,88.63" origBoundary="-111.08,-112.76,96.59,88.63" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.70" length="13.91" width="3.30" shape="9.81,4.34 7.53,3.91 5.52,3.93 3.81,4.40 2.37,5.31 1.23,6.67 0.36,8.47 -0.22,10.73"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="23.94" width="3.30" shape="9.81,4.34 -13.31,-1.86"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="13.84" length="5.45" width="3.30" shape="9.81,4.34 6.78,3.28 4.81,2.23"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="13.84" length="18.30" width="3.30" shape="4.81,2.23 3.99,1.80 1.47,-0.11 -0.81,-2.44 -2.83,-5.19 -4.60,-8.37 -6.11,-11.97"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="12.91" length="20.57" width="3.30" shape="-3.01,-13.10 -1.69,-9.94 -0.15,-7.15 1.59,-4.74 3.55,-2.70 5.71,-1.04 8.08,0.24 10.67,1.15"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="24.11" width="3.30" shape="-3.01,-13.10 -2.27,-10.56 -1.56,-7.18 -0.92,-3.30 -0.41,0.76 -0.09,4.67 -0.01,8.10 -0.22,10.73"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="8.22" length="22.01" width="3.30" shape="-3.01,-13.10 -1.84,-9.07 -1.55,-5.85 -2.14,-3.44 -3.61,-1.83 -5.96,-1.03 -9.20,-1.04 -13.31,-1.86"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="6.59" length="13.56" width="3.30" shape="-12.46,-5.05 -9.92,-4.54 -7.93,-4.54 -6.48,-5.03 -5.57,-6.02 -5.21,-7.50 -5.39,-9.49 -6.11,-11.97"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="13.89" length="23.94" width="3.30" shape="-12.46,-5.05 10.67,1.15"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="10.26" length="6.30" width="3.30" shape="-12.46,-5.05 -8.69,-3.78 -6.62,-2.71"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="10.26" length="16.08" width="3.30" shape="-6.62,-2.71 -5.60,-2.19 -3.18,-0.27 -1.43,1.99 -0.36,4.57 0.05,7.48 -0.22,10.73"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="9.10" length="17.38" width="3.30" shape="-3.47,10.15 -3.28,7.72 -3.63,5.52 -4.50,3.56 -5.91,1.85 -7.84,0.37 -10.31,-0.86 -13.31,-1.86"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="22.41" width="3.30" shape="-3.47,10.15 -3.25,7.62 -3.31,4.44 -3.60,0.86 -4.08,-2.84 -4.69,-6.39 -5.38,-9.52 -6.11,-11.97"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="9.04" length="19.61" width="3.30" shape="-3.47,10.15 -2.65,6.98 -1.43,4.43 0.18,2.52 2.20,1.23 4.62,0.57 7.44,0.55 10.67,1.15"/>
    </edge>

    <edge id="A0_in" from="A0" to="C" priority="2">
        <lane id="A0_in_0" index="0" speed="13.89" length="89.40" width="3.30" shape="96.16,27.47 9.81,4.34"/>
    </edge>
    <edge id="A0_out" from="C" to="A0" priority="2">
        <lane id="A0_out_0" index="0" speed="13.89" length="89.40" width="3.30" shape="10.67,1.15 97.02,24.29"/>
    </edge>
    <edge id="A1_in" from="A1" to="C" priority="1">
        <lane id="A1_in_0" index="0" speed="13.89" length="79.40" width="3.30" shape="-17.25,88.34 -3.47,10.15"/>
    </edge>
    <edge id="A1_out" from="C" to="A1" priority="1">
        <lane id="A1_out_0" index="0" speed="13.89" length="79.40" width="3.30" shape="-0.22,10.73 -14.01,88.92"/>
    </edge>
    <edge id="A2_in" from="A2" to="C" priority="2">
        <lane id="A2_in_0" index="0" speed="13.89" length="101.66" width="3.30" shape="-110.65,-31.35 -12.46,-5.05"/>
    </edge>
    <edge id="A2_out" from="C" to="A2" priority="2">
        <lane id="A2_out_0" index="0" speed="13.89" length="101.66" width="3.30" shape="-13.31,-1.86 -111.51,-28.17"/>
    </edge>
    <edge id="A3_in" from="A3" to="C" priority="1">
        <lane id="A3_in_0" index="0" speed="13.89" length="106.66" width="3.30" shape="-39.49,-113.32 -3.01,-13.10"/>
    </edge>
    <edge id="A3_out" from="C" to="A3" priority="1">
        <lane id="A3_out_0" index="0" speed="13.89" length="106.66" width="3.30" shape="-6.11,-11.97 -42.59,-112.20"/>
    </edge>

    <junction id="A0" type="dead_end" x="96.59" y="25.88" incLanes="A0_out_0" intLanes="" shape="96.59,25.88 97.44,22.69 96.59,25.88"/>
    <junction id="A1" type="dead_end" x="-15.63" y="88.63" incLanes="A1_out_0" intLanes="" shape="-15.63,88.63 -12.38,89.20 -15.63,88.63"/>
    <junction id="A2" type="dead_end" x="-111.08" y="-29.76" incLanes="A2_out_0" intLanes="" shape="-111.08,-29.76 -111.93,-26.57 -111.08,-29.76"/>
    <junction id="A3" type="dead_end" x="-41.04" y="-112.76" incLanes="A3_out_0" intLanes="" shape="-41.04,-112.76 -44.14,-111.63 -41.04,-112.76"/>
    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="A0_in_0 A3_in_0 A2_in_0 A1_in_0" intLanes=":C_0_0 :C_1_0 :C_12_0 :C_3_0 :C_4_0 :C_5_0 :C_6_0 :C_7_0 :C_13_0 :C_9_0 :C_10_0 :C_11_0" shape="9.39,5.93 11.09,-0.44 8.36,-1.45 5.89,-2.93 3.66,-4.90 1.70,-7.34 -0.01,-10.26 -1.46,-13.66 -7.66,-11.41 -7.12,-9.45 -7.08,-7.95 -7.56,-6.93 -8.54,-6.36 -10.03,-6.27 -12.03,-6.64 -13.74,-0.26 -10.73,0.76 -8.35,2.05 -6.59,3.60 -5.47,5.42 -4.97,7.51 -5.09,9.87 1.41,11.01 1.97,8.96 2.84,7.38 4.01,6.30 5.49,5.69 7.29,5.57" radius="7.00">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="000000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="000011000000" foes="110011110000" cont="1"/>
        <request index="3"  response="000010000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000110000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011110000110" foes="011110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000000000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000000011" foes="110000110011" cont="1"/>
        <request index="9"  response="000000000010" foes="000000100010" cont="0"/>
        <request index="10" response="000111000110" foes="000111100110" cont="0"/>
        <request index="11" response="000110011110" foes="000110011110" cont="0"/>
    </junction>

    <junction id=":C_12_0" type="internal" x="4.81" y="2.23" incLanes=":C_2_0 A2_in_0" intLanes=":C_4_0 :C_5_0 :C_6_0 :C_7_0 :C_10_0 :C_11_0"/>
    <junction id=":C_13_0" type="internal" x="-6.62" y="-2.71" incLanes=":C_8_0 A0_in_0" intLanes=":C_0_0 :C_1_0 :C_4_0 :C_5_0 :C_10_0 :C_11_0"/>

    <connection from="A0_in" to="A1_out" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="M"/>
    <connection from="A0_in" to="A2_out" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="M"/>
    <connection from="A0_in" to="A3_out" fromLane="0" toLane="0" via=":C_2_0" dir="l" state="m"/>
    <connection from="A1_in" to="A2_out" fromLane="0" toLane="0" via=":C_9_0" dir="r" state="m"/>
    <connection from="A1_in" to="A3_out" fromLane="0" toLane="0" via=":C_10_0" dir="s" state="m"/>
    <connection from="A1_in" to="A0_out" fromLane="0" toLane="0" via=":C_11_0" dir="l" state="m"/>
    <connection from="A2_in" to="A3_out" fromLane="0" toLane="0" via=":C_6_0" dir="r" state="M"/>
    <connection from="A2_in" to="A0_out" fromLane="0" toLane="0" via=":C_7_0" dir="s" state="M"/>
    <connection from="A2_in" to="A1_out" fromLane="0" toLane="0" via=":C_8_0" dir="l" state="m"/>
    <connection from="A3_in" to="A0_out" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="m"/>
    <connection from="A3_in" to="A1_out" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="m"/>
    <connection from="A3_in" to="A2_out" fromLane="0" toLane="0" via=":C_5_0" dir="l" state="m"/>

    <connection from=":C_0" to="A1_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="A2_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="A3_out" fromLane="0" toLane="0" via=":C_12_0" dir="l" state="m"/>
    <connection from=":C_12" to="A3_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_3" to="A0_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="A1_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_5" to="A2_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_6" to="A3_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_7" to="A0_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_8" to="A1_out" fromLane="0" toLane="0" via=":C_13_0" dir="l" state="m"/>
    <connection from=":C_13" to="A1_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_9" to="A2_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_10" to="A3_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="A0_out" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
