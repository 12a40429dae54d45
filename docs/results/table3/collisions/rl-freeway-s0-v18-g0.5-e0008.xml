<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T07:04:55.312237+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-sumo-k75ky6xe/routes_v18_g0.5_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-sumo-k75ky6xe/vtypes_v18_g0.5_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="docs/results/table3/collisions/rl-freeway-s0-v18-g0.5-e0008.xml"/>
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
        <seed value="916834540"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="56.20" type="collision" lane="road_2" pos="471.50" collider="m0.8" victim="ego" colliderType="fast" victimType="ego_policy" colliderSpeed="21.25" victimSpeed="18.20" colliderFront="471.50,-1.60" colliderBack="466.50,-1.60" victimFront="478.41,-1.60" victimBack="473.41,-1.60"/>
</collisions>
