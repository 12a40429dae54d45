<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:40:59.267700+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-29kli75z/routes_v16_g0.5_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-29kli75z/vtypes_v16_g0.5_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3/collisions/rl-freeway-s0-v16-g0.5-e0121.xml"/>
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
        <seed value="1411926983"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="39.80" type="collision" lane="road_1" pos="189.79" collider="ego" victim="m2.1" colliderType="ego_policy" victimType="slow" colliderSpeed="16.80" victimSpeed="15.41" colliderFront="189.79,-4.80" colliderBack="184.79,-4.80" victimFront="196.71,-4.80" victimBack="191.71,-4.80"/>
</collisions>
