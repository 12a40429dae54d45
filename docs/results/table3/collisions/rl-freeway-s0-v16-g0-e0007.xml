<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T07:05:08.334828+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-sumo-k75ky6xe/routes_v16_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-sumo-k75ky6xe/vtypes_v16_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="docs/results/table3/collisions/rl-freeway-s0-v16-g0-e0007.xml"/>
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
        <seed value="831302752"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="75.00" type="collision" lane="road_2" pos="943.38" collider="m2.3" victim="ego" colliderType="fast" victimType="ego_policy" colliderSpeed="24.10" victimSpeed="21.00" colliderFront="943.38,-1.60" colliderBack="938.38,-1.60" victimFront="950.10,-1.60" victimBack="945.10,-1.60"/>
</collisions>
