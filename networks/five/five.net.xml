<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T22:27:33.674607+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/five/five.nod.xml"/>
        <edge-files value="/work/main/networks/five/five.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/five/five.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-93.97,-100.00,100.00,93.97" origBoundary="-93.97,-100.00,100.00,93.97" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.52" length="15.73" width="3.20" shape="2.80,12.36 1.69,9.94 0.37,8.22 -1.16,7.18 -2.89,6.83 -4.83,7.18 -6.99,8.21 -9.35,9.93"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="23.08" width="3.20" shape="2.80,12.36 1.48,9.32 -0.17,6.56 -2.14,4.07 -4.43,1.86 -7.05,-0.08 -10.00,-1.74 -13.27,-3.13"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="13.89" length="25.37" width="3.20" shape="2.80,12.36 2.01,9.76 1.18,6.24 0.35,2.15 -0.41,-2.14 -1.03,-6.26 -1.45,-9.86 -1.60,-12.57"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="8.73" length="21.67" width="3.20" shape="2.80,12.36 1.75,8.66 1.52,5.52 2.10,2.96 3.50,0.96 5.71,-0.46 8.73,-1.32 12.57,-1.60"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="7.36" length="15.01" width="3.20" shape="12.57,1.60 9.91,1.80 7.82,2.39 6.29,3.38 5.32,4.76 4.92,6.53 5.08,8.70 5.80,11.27"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="13.89" length="23.66" width="3.20" shape="12.57,1.60 9.98,1.89 6.71,2.69 3.05,3.87 -0.69,5.30 -4.20,6.87 -7.19,8.46 -9.35,9.93"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="13.89" length="26.32" width="3.20" shape="12.57,1.60 9.81,1.43 6.08,0.96 1.78,0.28 -2.70,-0.55 -6.97,-1.44 -10.62,-2.33 -13.27,-3.13"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="10.04" length="7.47" width="3.20" shape="12.57,1.60 8.81,1.31 5.63,0.44 5.28,0.25"/>
    </edge>
    <edge id=":C_20" function="internal">
        <lane id=":C_20_0" index="0" speed="10.04" length="15.49" width="3.20" shape="5.28,0.25 3.03,-1.00 1.00,-3.03 -0.44,-5.63 -1.31,-8.81 -1.60,-12.57"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="8.89" length="17.77" width="3.20" shape="1.60,-12.57 1.82,-9.66 2.50,-7.20 3.61,-5.18 5.18,-3.61 7.20,-2.50 9.66,-1.82 12.57,-1.60"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="13.89" length="24.26" width="3.20" shape="1.60,-12.57 1.74,-9.92 2.13,-6.48 2.72,-2.57 3.43,1.49 4.22,5.36 5.03,8.73 5.80,11.27"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="25.88" width="3.20" shape="1.60,-12.57 1.38,-8.85 0.71,-5.30 -0.41,-1.92 -1.97,1.30 -3.98,4.35 -6.44,7.22 -9.35,9.93"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="8.87" length="22.39" width="3.20" shape="1.60,-12.57 1.30,-8.74 0.39,-5.74 -1.13,-3.56 -3.26,-2.21 -5.99,-1.69 -9.33,-2.00 -13.27,-3.13"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="7.52" length="15.73" width="3.20" shape="-12.18,-6.14 -9.37,-5.32 -7.00,-5.09 -5.05,-5.43 -3.54,-6.35 -2.46,-7.85 -1.82,-9.92 -1.60,-12.57"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="13.89" length="25.21" width="3.20" shape="-12.18,-6.14 -9.59,-5.35 -6.09,-4.49 -2.04,-3.63 2.21,-2.85 6.30,-2.20 9.87,-1.76 12.57,-1.60"/>
    </edge>
    <edge id=":C_14" function="internal">
        <lane id=":C_14_0" index="0" speed="13.89" length="4.68" width="3.20" shape="-12.18,-6.14 -8.52,-4.58 -7.91,-4.24"/>
    </edge>
    <edge id=":C_15" function="internal">
        <lane id=":C_15_0" index="0" speed="8.47" length="4.40" width="3.20" shape="-12.18,-6.14 -8.37,-4.44 -8.18,-4.31"/>
    </edge>
    <edge id=":C_21" function="internal">
        <lane id=":C_21_0" index="0" speed="13.89" length="21.21" width="3.20" shape="-7.91,-4.24 -5.23,-2.72 -2.30,-0.55 0.27,1.94 2.48,4.74 4.32,7.85 5.80,11.27"/>
    </edge>
    <edge id=":C_22" function="internal">
        <lane id=":C_22_0" index="0" speed="8.47" length="18.04" width="3.20" shape="-8.18,-4.31 -5.69,-2.55 -4.15,-0.45 -3.74,1.84 -4.48,4.34 -6.34,7.03 -9.35,9.93"/>
    </edge>
    <edge id=":C_16" function="internal">
        <lane id=":C_16_0" index="0" speed="6.99" length="14.81" width="3.20" shape="-11.40,7.48 -9.42,5.57 -8.19,3.79 -7.70,2.14 -7.97,0.62 -8.99,-0.76 -10.76,-2.01 -13.27,-3.13"/>
    </edge>
    <edge id=":C_17" function="internal">
        <lane id=":C_17_0" index="0" speed="13.89" length="23.08" width="3.20" shape="-11.40,7.48 -8.80,5.06 -6.60,2.49 -4.80,-0.23 -3.40,-3.10 -2.40,-6.11 -1.80,-9.27 -1.60,-12.57"/>
    </edge>
    <edge id=":C_18" function="internal">
        <lane id=":C_18_0" index="0" speed="13.89" length="25.84" width="3.20" shape="-11.40,7.48 -9.13,5.96 -5.85,4.27 -1.93,2.56 2.24,0.96 6.30,-0.36 9.87,-1.27 12.57,-1.60"/>
    </edge>
    <edge id=":C_19" function="internal">
        <lane id=":C_19_0" index="0" speed="8.87" length="22.39" width="3.20" shape="-11.40,7.48 -8.08,5.07 -5.05,3.64 -2.30,3.19 0.15,3.73 2.32,5.26 4.21,7.77 5.80,11.27"/>
    </edge>

    <edge id="A0_in" from="A0" to="C" priority="2">
        <lane id="A0_in_0" index="0" speed="13.89" length="87.43" width="3.20" shape="100.00,1.60 12.57,1.60"/>
    </edge>
    <edge id="A0_out" from="C" to="A0" priority="2">
        <lane id="A0_out_0" index="0" speed="13.89" length="87.43" width="3.20" shape="12.57,-1.60 100.00,-1.60"/>
    </edge>
    <edge id="A1_in" from="A1" to="C" priority="1">
        <lane id="A1_in_0" index="0" speed="13.89" length="87.43" width="3.20" shape="32.70,94.52 2.80,12.36"/>
    </edge>
    <edge id="A1_out" from="C" to="A1" priority="1">
        <lane id="A1_out_0" index="0" speed="13.89" length="87.43" width="3.20" shape="5.80,11.27 35.70,93.42"/>
    </edge>
    <edge id="A2_in" from="A2" to="C" priority="1">
        <lane id="A2_in_0" index="0" speed="13.89" length="86.45" width="3.20" shape="-77.63,63.05 -11.40,7.48"/>
    </edge>
    <edge id="A2_out" from="C" to="A2" priority="1">
        <lane id="A2_out_0" index="0" speed="13.89" length="86.45" width="3.20" shape="-9.35,9.93 -75.57,65.51"/>
    </edge>
    <edge id="A3_in" from="A3" to="C" priority="2">
        <lane id="A3_in_0" index="0" speed="13.89" length="86.46" width="3.20" shape="-93.42,-35.70 -12.18,-6.14"/>
    </edge>
    <edge id="A3_out" from="C" to="A3" priority="2">
        <lane id="A3_out_0" index="0" speed="13.89" length="86.46" width="3.20" shape="-13.27,-3.13 -94.52,-32.70"/>
    </edge>
    <edge id="A4_in" from="A4" to="C" priority="1">
        <lane id="A4_in_0" index="0" speed="13.89" length="87.43" width="3.20" shape="1.60,-100.00 1.60,-12.57"/>
    </edge>
    <edge id="A4_out" from="C" to="A4" priority="1">
        <lane id="A4_out_0" index="0" speed="13.89" length="87.43" width="3.20" shape="-1.60,-12.57 -1.60,-100.00"/>
    </edge>

    <junction id="A0" type="dead_end" x="100.00" y="0.00" incLanes="A0_out_0" intLanes="" shape="100.00,0.00 100.00,-3.20 100.00,0.00"/>
    <junction id="A1" type="dead_end" x="34.20" y="93.97" incLanes="A1_out_0" intLanes="" shape="34.20,93.97 37.21,92.88 34.20,93.97"/>
    <junction id="A2" type="dead_end" x="-76.60" y="64.28" incLanes="A2_out_0" intLanes="" shape="-76.60,64.28 -74.54,66.73 -76.60,64.28"/>
    <junction id="A3" type="dead_end" x="-93.97" y="-34.20" incLanes="A3_out_0" intLanes="" shape="-93.97,-34.20 -95.06,-31.19 -93.97,-34.20"/>
    <junction id="A4" type="dead_end" x="0.00" y="-100.00" incLanes="A4_out_0" intLanes="" shape="0.00,-100.00 -3.20,-100.00 0.00,-100.00"/>
    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="A1_in_0 A0_in_0 A4_in_0 A3_in_0 A2_in_0" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0 :C_6_0 :C_20_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0 :C_12_0 :C_13_0 :C_21_0 :C_22_0 :C_16_0 :C_17_0 :C_18_0 :C_19_0" shape="1.29,12.91 7.31,10.72 6.69,8.42 6.67,6.54 7.25,5.08 8.43,4.04 10.20,3.41 12.57,3.20 12.57,-3.20 9.71,-3.46 7.36,-4.24 5.54,-5.54 4.24,-7.36 3.46,-9.71 3.20,-12.57 -3.20,-12.57 -3.43,-10.21 -4.14,-8.47 -5.31,-7.34 -6.95,-6.82 -9.06,-6.92 -11.63,-7.64 -13.82,-1.62 -11.69,-0.65 -10.32,0.47 -9.71,1.71 -9.86,3.09 -10.77,4.61 -12.43,6.25 -8.32,11.16 -6.14,9.60 -4.19,8.79 -2.48,8.71 -0.99,9.37 0.27,10.77" radius="8.00">
        <request index="0"  response="00001000000000100000" foes="00001000010000100000" cont="0"/>
        <request index="1"  response="11111000000001100000" foes="11111000110001100000" cont="0"/>
        <request index="2"  response="01000111000011100000" foes="11100111110011100000" cont="0"/>
        <request index="3"  response="11000110001111100000" foes="11000110001111100000" cont="0"/>
        <request index="4"  response="00000000000000000000" foes="10000100001000000000" cont="0"/>
        <request index="5"  response="00000000000000000000" foes="10001100011000001111" cont="0"/>
        <request index="6"  response="00000000000000000000" foes="01111100111000001110" cont="0"/>
        <request index="7"  response="00000011000000000000" foes="01100011111000001100" cont="1"/>
        <request index="8"  response="01000010000000000000" foes="01000010000000001000" cont="0"/>
        <request index="9"  response="00000110000011110000" foes="11000110000011111000" cont="0"/>
        <request index="10" response="01001110000011100111" foes="11001110000011100111" cont="0"/>
        <request index="11" response="00111110000011000110" foes="00111110000011000110" cont="0"/>
        <request index="12" response="00000000000000000000" foes="00100000000010000100" cont="0"/>
        <request index="13" response="00000000000000000000" foes="01100000111110001100" cont="0"/>
        <request index="14" response="00000000000001110000" foes="11100000111001111100" cont="1"/>
        <request index="15" response="00000000000001100000" foes="11100000110001100011" cont="1"/>
        <request index="16" response="00000000000001000000" foes="00000000100001000010" cont="0"/>
        <request index="17" response="00001111000011000100" foes="00001111100011000110" cont="0"/>
        <request index="18" response="00001110001011000000" foes="00001110011111001110" cont="0"/>
        <request index="19" response="00001100011000110100" foes="00001100011000111110" cont="0"/>
    </junction>

    <junction id=":C_20_0" type="internal" x="5.28" y="0.25" incLanes=":C_7_0 A3_in_0" intLanes=":C_2_0 :C_3_0 :C_9_0 :C_10_0 :C_11_0 :C_12_0 :C_13_0 :C_17_0 :C_18_0"/>
    <junction id=":C_21_0" type="internal" x="-7.91" y="-4.24" incLanes=":C_14_0 A0_in_0" intLanes=":C_2_0 :C_3_0 :C_4_0 :C_5_0 :C_6_0 :C_9_0 :C_10_0 :C_11_0 :C_17_0 :C_18_0 :C_19_0"/>
    <junction id=":C_22_0" type="internal" x="-8.18" y="-4.31" incLanes=":C_15_0 A0_in_0" intLanes=":C_0_0 :C_1_0 :C_5_0 :C_6_0 :C_10_0 :C_11_0 :C_17_0 :C_18_0 :C_19_0"/>

    <connection from="A0_in" to="A1_out" fromLane="0" toLane="0" via=":C_4_0" dir="r" state="M"/>
    <connection from="A0_in" to="A2_out" fromLane="0" toLane="0" via=":C_5_0" dir="R" state="M"/>
    <connection from="A0_in" to="A3_out" fromLane="0" toLane="0" via=":C_6_0" dir="s" state="M"/>
    <connection from="A0_in" to="A4_out" fromLane="0" toLane="0" via=":C_7_0" dir="l" state="m"/>
    <connection from="A1_in" to="A2_out" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="m"/>
    <connection from="A1_in" to="A3_out" fromLane="0" toLane="0" via=":C_1_0" dir="R" state="m"/>
    <connection from="A1_in" to="A4_out" fromLane="0" toLane="0" via=":C_2_0" dir="s" state="m"/>
    <connection from="A1_in" to="A0_out" fromLane="0" toLane="0" via=":C_3_0" dir="l" state="m"/>
    <connection from="A2_in" to="A3_out" fromLane="0" toLane="0" via=":C_16_0" dir="r" state="m"/>
    <connection from="A2_in" to="A4_out" fromLane="0" toLane="0" via=":C_17_0" dir="R" state="m"/>
    <connection from="A2_in" to="A0_out" fromLane="0" toLane="0" via=":C_18_0" dir="s" state="m"/>
    <connection from="A2_in" to="A1_out" fromLane="0" toLane="0" via=":C_19_0" dir="l" state="m"/>
    <connection from="A3_in" to="A4_out" fromLane="0" toLane="0" via=":C_12_0" dir="r" state="M"/>
    <connection from="A3_in" to="A0_out" fromLane="0" toLane="0" via=":C_13_0" dir="s" state="M"/>
    <connection from="A3_in" to="A1_out" fromLane="0" toLane="0" via=":C_14_0" dir="L" state="m"/>
    <connection from="A3_in" to="A2_out" fromLane="0" toLane="0" via=":C_15_0" dir="l" state="m"/>
    <connection from="A4_in" to="A0_out" fromLane="0" toLane="0" via=":C_8_0" dir="r" state="m"/>
    <connection from="A4_in" to="A1_out" fromLane="0" toLane="0" via=":C_9_0" dir="s" state="m"/>
    <connection from="A4_in" to="A2_out" fromLane="0" toLane="0" via=":C_10_0" dir="L" state="m"/>
    <connection from="A4_in" to="A3_out" fromLane="0" toLane="0" via=":C_11_0" dir="l" state="m"/>

    <connection from=":C_0" to="A2_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="A3_out" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":C_2" to="A4_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_3" to="A0_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_4" to="A1_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_5" to="A2_out" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":C_6" to="A3_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_7" to="A4_out" fromLane="0" toLane="0" via=":C_20_0" dir="l" state="m"/>
    <connection from=":C_20" to="A4_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_8" to="A0_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_9" to="A1_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_10" to="A2_out" fromLane="0" toLane="0" dir="L" state="M"/>
    <connection from=":C_11" to="A3_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_12" to="A4_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_13" to="A0_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_14" to="A1_out" fromLane="0" toLane="0" via=":C_21_0" dir="L" state="m"/>
    <connection from=":C_21" to="A1_out" fromLane="0" toLane="0" dir="L" state="M"/>
    <connection from=":C_15" to="A2_out" fromLane="0" toLane="0" via=":C_22_0" dir="l" state="m"/>
    <connection from=":C_22" to="A2_out" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_16" to="A3_out" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_17" to="A4_out" fromLane="0" toLane="0" dir="R" state="M"/>
    <connection from=":C_18" to="A0_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_19" to="A1_out" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
