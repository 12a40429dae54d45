<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:38:01.163712+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-6aj0qhqk/routes_v18_g0.5_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-6aj0qhqk/vtypes_v18_g0.5_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3/collisions/rl-freeway-s0-v18-g0.5-e0079.xml"/>
    </output>

    <time>
        <step-length value="0.1"/>
    </time>

    <processing>
        <step-method.ballistic value="true"/>
        <collision.action value="warn"/>
        <collision.check-junctions value="false"/>
        <collision.mingap-factor value="1"/>
        <time-to-teleport value="-1"/>
        <lanechange.duration value="1"/>
    </processing>

    <report>
        <no-warnings value="true"/>
        <duration-log.disable value="true"/>
        <no-step-log value="true"/>
    </report>

    <random_number>
        <seed value="50714440"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="84.00" type="collision" lane="road_1" pos="1097.60" collider="ego" victim="m0.2" colliderType="ego_policy" victimType="slow" colliderSpeed="20.00" victimSpeed="17.25" colliderFront="1097.60,-4.48" colliderBack="1092.60,-4.48" victimFront="1104.51,-5.12" victimBack="1099.51,-5.12"/>
</collisions>
