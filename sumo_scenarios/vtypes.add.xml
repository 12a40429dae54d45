<?xml version="1.0" encoding="UTF-8"?>
<additional>
    <vTypeDistribution id="manual">
        <vType id="fast" vClass="passenger" length="5" minGap="2" accel="2.6" decel="4.5" sigma="0" maxSpeed="25" speedFactor="1" speedDev="0" color="1,1,0" actionStepLength="1" lcStrategic="-1" lcCooperative="-1" probability="0.1"/>
        <vType id="slow" vClass="passenger" length="5" minGap="2" accel="2.6" decel="4.5" sigma="0" maxSpeed="18" speedFactor="1" speedDev="0" color="0,0.6,1" actionStepLength="1" lcStrategic="-1" lcCooperative="-1" probability="0.9"/>
    </vTypeDistribution>
    <vType id="ego_policy" vClass="passenger" length="5" minGap="2" accel="2.6" decel="4.5" sigma="0" maxSpeed="21" speedFactor="1" speedDev="0" color="1,0,0" lcStrategic="-1" lcCooperative="-1"/>
    <vType id="ego_default" vClass="passenger" length="5" minGap="2" accel="2.6" decel="4.5" sigma="0" maxSpeed="21" speedFactor="1" speedDev="0" color="1,0,1" actionStepLength="1"/>
    <vType id="ego_manual" vClass="passenger" length="5" minGap="2" accel="2.6" decel="4.5" sigma="0" maxSpeed="21" speedFactor="1" speedDev="0" color="1,0.5,0" actionStepLength="1" lcStrategic="-1" lcCooperative="-1"/>
</additional>
