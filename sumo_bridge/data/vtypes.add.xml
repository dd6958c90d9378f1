<?xml version="1.0" encoding="UTF-8"?>
<!-- Vehicle types of gcil-sumo scenes (loaded with every simulation). Agents are driven
     by SUMO's Krauss model; speedDev makes the SUMO seed matter. latAlignment keeps
     bicycles and motorcycles at the right edge so that cars may pass them (sublanes). -->
<additional>
    <!-- the ego is moved by the bicycle model; IDM without dawdling keeps it from drawing on the
         random stream its lane shares with the agents (with Krauss the follower changed) -->
    <vType id="ego" vClass="passenger" length="4.5" width="1.8" minGap="2.5" maxSpeed="13.89" sigma="0" speedDev="0" carFollowModel="IDM" color="red" guiShape="passenger"/>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" accel="2.6" decel="4.5" sigma="0.5" speedDev="0.1" color="yellow"/>
    <vType id="van" vClass="delivery" length="5.5" width="2.0" accel="2.0" decel="4.0" sigma="0.5" speedDev="0.1" color="white" guiShape="delivery"/>
    <vType id="truck" vClass="truck" length="7.5" width="2.4" accel="1.3" decel="4.0" sigma="0.5" speedDev="0.1" maxSpeed="11.1" color="blue" guiShape="truck"/>
    <vType id="motorcycle" vClass="motorcycle" length="2.2" width="0.9" accel="3.5" decel="6.0" sigma="0.5" speedDev="0.1" color="magenta" latAlignment="right" guiShape="motorcycle"/>
    <vType id="bicycle" vClass="bicycle" length="1.7" width="0.65" accel="1.2" decel="3.0" sigma="0.5" speedDev="0.1" maxSpeed="5.5" color="green" latAlignment="right" guiShape="bicycle"/>
</additional>
