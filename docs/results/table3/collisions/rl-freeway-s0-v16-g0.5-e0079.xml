<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-15T10:48:23.235343+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/sumo_scenarios/freeway.net.xml"/>
        <route-files value="/tmp/freeway-batch-o2bs7xnc/freeway-sumo-vinbmi_n/routes_v16_g0.5_f0.1_road.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-o2bs7xnc/freeway-sumo-vinbmi_n/vtypes_v16_g0.5_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="docs/results/table3/collisions/rl-freeway-s0-v16-g0.5-e0079.xml"/>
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
        <seed value="1783266408"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="89.00" type="collision" lane="road_0" pos="1036.12" collider="m0.7" victim="ego" colliderType="slow" victimType="ego_policy" colliderSpeed="15.57" victimSpeed="15.00" colliderFront="1036.12,-8.00" colliderBack="1031.12,-8.00" victimFront="1043.10,-8.00" victimBack="1038.10,-8.00"/>
</collisions>
