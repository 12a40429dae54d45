<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:25:01.299183+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-3ln22o7o/routes_v16_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-3ln22o7o/vtypes_v16_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3-instant/collisions/rl-freeway-s0-v16-g0-e0132.xml"/>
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
        <seed value="690498521"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="39.10" type="collision" lane="road_1" pos="137.35" collider="ego" victim="m0.6" colliderType="ego_policy" victimType="slow" colliderSpeed="17.00" victimSpeed="16.00" colliderFront="137.35,-4.80" colliderBack="132.35,-4.80" victimFront="144.27,-4.80" victimBack="139.27,-4.80"/>
</collisions>
