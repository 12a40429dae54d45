<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16T19:45:30.029449+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-fkp4aomn/freeway-sumo-r9jz18l_/routes_v16_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-fkp4aomn/freeway-sumo-r9jz18l_/vtypes_v16_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="docs/results/table3-instant/collisions/rl-freeway-s0-v16-g0-e0109.xml"/>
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
        <seed value="851141537"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="75.50" type="collision" lane="road_2" pos="921.60" collider="ego" victim="m2.6" colliderType="ego_policy" victimType="fast" colliderSpeed="18.00" victimSpeed="16.00" colliderFront="921.60,-1.60" colliderBack="916.60,-1.60" victimFront="928.60,-1.60" victimBack="923.60,-1.60"/>
</collisions>
