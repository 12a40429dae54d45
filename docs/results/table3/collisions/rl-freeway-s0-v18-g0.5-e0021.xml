<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:37:56.834820+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-6aj0qhqk/routes_v18_g0.5_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-6aj0qhqk/vtypes_v18_g0.5_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3/collisions/rl-freeway-s0-v18-g0.5-e0021.xml"/>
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
        <seed value="114612005"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="72.60" type="collision" lane="road_1" pos="890.14" collider="ego" victim="m0.0" colliderType="ego_policy" victimType="fast" colliderSpeed="17.80" victimSpeed="11.97" colliderFront="890.14,-4.80" colliderBack="885.14,-4.80" victimFront="897.11,-4.80" victimBack="892.11,-4.80"/>
</collisions>
