<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:41:06.757779+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-6aj0qhqk/routes_v16_g0.5_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-i49hbgpq/freeway-sumo-6aj0qhqk/vtypes_v16_g0.5_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/table3/collisions/rl-freeway-s0-v16-g0.5-e0236.xml"/>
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
        <seed value="1348392174"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="42.10" type="collision" lane="road_1" pos="245.99" collider="ego" victim="m1.9" colliderType="ego_policy" victimType="fast" colliderSpeed="18.80" victimSpeed="11.10" colliderFront="245.99,-4.80" colliderBack="240.99,-4.80" victimFront="252.57,-4.80" victimBack="247.57,-4.80"/>
</collisions>
