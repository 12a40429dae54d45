<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:25:07.790863+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-3ln22o7o/routes_v16_g0_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-sv1lnj4g/freeway-sumo-3ln22o7o/vtypes_v16_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3-instant/collisions/rl-freeway-s0-v16-g0-e0237.xml"/>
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
        <seed value="374898671"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="36.10" type="side" lane="road_1" pos="133.20" collider="ego" victim="m2.4" colliderType="ego_policy" victimType="slow" colliderSpeed="21.00" victimSpeed="16.00" colliderFront="133.20,-4.80" colliderBack="128.20,-4.80" victimFront="134.70,-4.80" victimBack="129.70,-4.80"/>
</collisions>
