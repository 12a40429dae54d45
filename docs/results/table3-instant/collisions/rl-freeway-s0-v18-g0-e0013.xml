<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:22:37.388467+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-j9tli_wv/routes_v18_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-j9tli_wv/vtypes_v18_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3-instant/collisions/rl-freeway-s0-v18-g0-e0013.xml"/>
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
        <seed value="657864584"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="47.20" type="collision" lane="road_0" pos="272.91" collider="ego" victim="m0.10" colliderType="ego_policy" victimType="fast" colliderSpeed="17.60" victimSpeed="13.28" colliderFront="272.91,-8.00" colliderBack="267.91,-8.00" victimFront="279.48,-8.00" victimBack="274.48,-8.00"/>
</collisions>
