<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:36:30.435946+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-29kli75z/routes_v18_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-29kli75z/vtypes_v18_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3/collisions/rl-freeway-s0-v18-g0-e0141.xml"/>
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
        <seed value="1569046833"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="48.90" type="collision" lane="road_2" pos="391.84" collider="m0.4" victim="ego" colliderType="fast" victimType="ego_policy" colliderSpeed="24.68" victimSpeed="20.00" colliderFront="391.84,-1.60" colliderBack="386.84,-1.60" victimFront="398.60,-2.24" victimBack="393.60,-2.24"/>
</collisions>
