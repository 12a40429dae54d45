<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-15T10:47:56.236364+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-o2bs7xnc/freeway-sumo-f_dkzdal/routes_v18_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-o2bs7xnc/freeway-sumo-f_dkzdal/vtypes_v18_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="docs/results/table3/collisions/rl-freeway-s0-v18-g0-e0046.xml"/>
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
        <seed value="766469984"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="89.10" type="collision" lane="road_2" pos="1204.31" collider="ego" victim="m2.3" colliderType="ego_policy" victimType="slow" colliderSpeed="20.40" victimSpeed="18.00" colliderFront="1204.31,-1.60" colliderBack="1199.31,-1.60" victimFront="1211.10,-1.60" victimBack="1206.10,-1.60"/>
</collisions>
