<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:25:10.039033+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-j9tli_wv/routes_v16_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-j9tli_wv/vtypes_v16_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3-instant/collisions/rl-freeway-s0-v16-g0-e0273.xml"/>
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
        <seed value="766049748"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="37.70" type="collision" lane="road_0" pos="151.51" collider="ego" victim="m0.5" colliderType="ego_policy" victimType="fast" colliderSpeed="15.60" victimSpeed="11.20" colliderFront="151.51,-8.00" colliderBack="146.51,-8.00" victimFront="158.50,-8.00" victimBack="153.50,-8.00"/>
</collisions>
