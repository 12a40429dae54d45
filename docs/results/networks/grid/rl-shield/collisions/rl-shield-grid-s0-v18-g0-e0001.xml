<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:29:05.017640+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/docs/results/networks/_nets/grid.net.xml"/>
        <route-files value="/tmp/freeway-batch-ltq_f6az/freeway-sumo-8gd4vu7n/routes_v18_g0_f0.1_A0A1.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-ltq_f6az/freeway-sumo-8gd4vu7n/vtypes_v18_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/networks/grid/rl-shield/collisions/rl-shield-grid-s0-v18-g0-e0001.xml"/>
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
        <seed value="1830961676"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="73.10" type="collision" lane="A1B1_1" pos="208.38" collider="ego" victim="m0.7" colliderType="ego_policy" victimType="slow" colliderSpeed="1.89" victimSpeed="0.30" colliderFront="218.78,248.40" colliderBack="213.78,248.40" victimFront="225.63,248.40" victimBack="220.63,248.40"/>
</collisions>
