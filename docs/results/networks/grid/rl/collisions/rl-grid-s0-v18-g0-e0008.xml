<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:28:57.727142+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/docs/results/networks/_nets/grid.net.xml"/>
        <route-files value="/tmp/freeway-batch-wxfh5oid/freeway-sumo-ce5ahu8d/routes_v18_g0_f0.1_A0A1.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-wxfh5oid/freeway-sumo-ce5ahu8d/vtypes_v18_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/networks/grid/rl/collisions/rl-grid-s0-v18-g0-e0008.xml"/>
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
        <seed value="1497229705"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="43.00" type="collision" lane="A0A1_0" pos="216.67" collider="ego" victim="m0.10" colliderType="ego_policy" victimType="slow" colliderSpeed="15.89" victimSpeed="8.21" colliderFront="4.80,223.07" colliderBack="4.80,218.07" victimFront="4.80,229.68" victimBack="4.80,224.68"/>
</collisions>
