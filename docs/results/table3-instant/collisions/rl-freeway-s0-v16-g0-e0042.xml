<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16T19:45:25.943364+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-fkp4aomn/freeway-sumo-15sed2pf/routes_v16_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-fkp4aomn/freeway-sumo-15sed2pf/vtypes_v16_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="docs/results/table3-instant/collisions/rl-freeway-s0-v16-g0-e0042.xml"/>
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
        <seed value="2031951975"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="74.00" type="collision" lane="road_2" pos="866.19" collider="ego" victim="m2.7" colliderType="ego_policy" victimType="slow" colliderSpeed="19.20" victimSpeed="16.00" colliderFront="866.19,-1.60" colliderBack="861.19,-1.60" victimFront="873.00,-1.60" victimBack="868.00,-1.60"/>
</collisions>
