<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T18:30:19.987912+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/test/test.nod.xml"/>
        <edge-files value="/work/main/networks/test/test.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/test/test.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-96.59,-109.93,99.03,99.03" origBoundary="-96.59,-109.93,99.03,99.03" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="11.20" length="19.99" width="3.20" shape="0.12,12.35 -0.51,9.35 -1.53,6.69 -2.93,4.35 -4.70,2.35 -6.86,0.69 -9.40,-0.64 -12.32,-1.64"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="24.71" width="3.20" shape="0.12,12.35 -0.21,9.69 -0.58,6.18 -0.96,2.16 -1.33,-2.04 -1.65,-6.06 -1.89,-9.58 -2.03,-12.26"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="8.87" length="21.44" width="3.20" shape="0.12,12.35 -0.12,8.62 0.30,5.54 1.39,3.13 3.13,1.39 5.54,0.30 8.62,-0.12 12.35,0.12"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="7.53" length="15.11" width="3.20" shape="11.90,3.29 9.27,3.12 7.11,3.42 5.41,4.18 4.18,5.41 3.42,7.11 3.12,9.27 3.29,11.90"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="24.73" width="3.20" shape="11.90,3.29 9.26,2.86 5.78,2.23 1.81,1.46 -2.32,0.62 -6.27,-0.22 -9.72,-1.00 -12.32,-1.64"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="10.78" length="6.03" width="3.20" shape="11.90,3.29 8.32,2.51 6.14,1.60"/>
    </edge>
    <edge id=":C_12" function="internal">
        <lane id=":C_12_0" index="0" speed="10.78" length="17.05" width="3.20" shape="6.14,1.60 5.27,1.25 2.75,-0.49 0.76,-2.72 -0.70,-5.42 -1.63,-8.60 -2.03,-12.26"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="9.71" length="18.53" width="3.20" shape="1.17,-12.37 1.49,-9.43 2.24,-6.87 3.41,-4.70 5.01,-2.92 7.03,-1.52 9.48,-0.51 12.35,0.12"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="13.89" length="24.38" width="3.20" shape="1.17,-12.37 1.30,-9.71 1.54,-6.24 1.86,-2.28 2.22,1.84 2.59,5.80 2.96,9.26 3.29,11.90"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="8.83" length="21.50" width="3.20" shape="1.17,-12.37 1.02,-8.61 0.27,-5.59 -1.06,-3.31 -2.99,-1.78 -5.51,-0.99 -8.62,-0.94 -12.32,-1.64"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="7.49" length="15.08" width="3.20" shape="-11.49,-4.74 -8.89,-4.24 -6.71,-4.28 -4.94,-4.83 -3.59,-5.90 -2.66,-7.50 -2.14,-9.62 -2.03,-12.26"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="13.89" length="24.34" width="3.20" shape="-11.49,-4.74 -8.91,-4.10 -5.52,-3.33 -1.64,-2.50 2.41,-1.68 6.30,-0.92 9.72,-0.30 12.35,0.12"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="12.18" length="5.03" width="3.20" shape="-11.49,-4.74 -8.02,-3.55 -6.82,-2.91"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="12.18" length="18.73" width="3.20" shape="-6.82,-2.91 -5.01,-1.96 -2.44,0.02 -0.33,2.39 1.33,5.17 2.53,8.34 3.29,11.90"/>
    </edge>

    <edge id="E_in" from="E" to="C" priority="2">
        <lane id="E_in_0" index="0" speed="13.89" length="87.76" width="3.20" shape="98.81,15.50 11.90,3.29"/>
    </edge>
    <edge id="E_out" from="C" to="E" priority="2">
        <lane id="E_out_0" index="0" speed="13.89" length="87.76" width="3.20" shape="12.35,0.12 99.25,12.34"/>
    </edge>
    <edge id="N_in" from="N" to="C" priority="1">
        <lane id="N_in_0" index="0" speed="13.89" length="87.76" width="3.20" shape="12.34,99.25 0.12,12.35"/>
    </edge>
    <edge id="N_out" from="C" to="N" priority="1">
        <lane id="N_out_0" index="0" speed="13.89" length="87.76" width="3.20" shape="3.29,11.90 15.50,98.81"/>
    </edge>
    <edge id="S_in" from="S" to="C" priority="1">
        <lane id="S_in_0" index="0" speed="13.89" length="97.67" width="3.20" shape="-2.24,-109.99 1.17,-12.37"/>
    </edge>
    <edge id="S_out" from="C" to="S" priority="1">
        <lane id="S_out_0" index="0" speed="13.89" length="97.67" width="3.20" shape="-2.03,-12.26 -5.44,-109.87"/>
    </edge>
    <edge id="W_in" from="W" to="C" priority="2">
        <lane id="W_in_0" index="0" speed="13.89" length="87.67" width="3.20" shape="-96.18,-27.43 -11.49,-4.74"/>
    </edge>
    <edge id="W_out" from="C" to="W" priority="2">
        <lane id="W_out_0" index="0" speed="13.89" length="87.67" width="3.20" shape="-12.32,-1.64 -97.00,-24.33"/>
    </edge>

    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="N_in_0 E_in_0 S_in_0 W_in_0" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_12_0 :C_6_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_13_0" shape="-1.46,12.57 4.87,11.68 4.75,9.29 5.14,7.40 6.02,6.02 7.40,5.14 9.29,4.75 11.68,4.87 12.57,-1.46 9.67,-2.14 7.28,-3.27 5.39,-4.87 4.01,-6.93 3.13,-9.45 2.77,-12.43 -3.63,-12.21 -3.76,-9.82 -4.33,-7.99 -5.35,-6.73 -6.81,-6.02 -8.72,-5.87 -11.08,-6.28 -12.73,-0.10 -9.68,0.99 -7.10,2.48 -4.99,4.39 -3.34,6.71 -2.17,9.43" radius="8.00">
        <request index="0"  response="000000010000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000110000" foes="111100110000" cont="0"/>
        <request index="2"  response="110011110000" foes="110011110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000000" foes="100110000111" cont="0"/>
        <request index="5"  response="011000000000" foes="011110000110" cont="1"/>
        <request index="6"  response="010000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="110000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="110000110011" foes="110000110011" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000000000000" foes="000111100110" cont="0"/>
        <request index="11" response="000000011000" foes="000110011110" cont="1"/>
    </junction>
    <junction id="E" type="dead_end" x="99.03" y="13.92" incLanes="E_out_0" intLanes="" shape="99.03,13.92 99.48,10.75 99.03,13.92"/>
    <junction id="N" type="dead_end" x="13.92" y="99.03" incLanes="N_out_0" intLanes="" shape="13.92,99.03 17.09,98.58 13.92,99.03"/>
    <junction id="S" type="dead_end" x="-3.84" y="-109.93" incLanes="S_out_0" intLanes="" shape="-3.84,-109.93 -7.04,-109.82 -3.84,-109.93"/>
    <junction id="W" type="dead_end" x="-96.59" y="-25.88" incLanes="W_out_0" intLanes="" shape="-96.59,-25.88 -97.42,-22.79 -96.59,-25.88"/>

    <junction id=":C_12_0" type="internal" x="6.14" y="1.60" incLanes=":C_5_0 W_in_0" intLanes=":C_1_0 :C_2_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0"/>
    <junction id=":C_13_0" type="internal" x="-6.82" y="-2.91" incLanes=":C_11_0 E_in_0" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_7_0 :C_8_0"/>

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
