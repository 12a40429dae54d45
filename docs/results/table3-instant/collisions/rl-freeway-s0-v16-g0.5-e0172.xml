<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:26:37.595105+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-3ln22o7o/routes_v16_g0.5_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-3ln22o7o/vtypes_v16_g0.5_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3-instant/collisions/rl-freeway-s0-v16-g0.5-e0172.xml"/>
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
    </processing>

    <report>
        <no-warnings value="true"/>
        <duration-log.disable value="true"/>
        <no-step-log value="true"/>
    </report>

    <random_number>
        <seed value="280414560"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="58.10" type="collision" lane="road_0" pos="588.39" collider="ego" victim="m0.0" colliderType="ego_policy" victimType="slow" colliderSpeed="17.80" victimSpeed="14.85" colliderFront="588.39,-8.00" colliderBack="583.39,-8.00" victimFront="595.11,-8.00" victimBack="590.11,-8.00"/>
</collisions>
