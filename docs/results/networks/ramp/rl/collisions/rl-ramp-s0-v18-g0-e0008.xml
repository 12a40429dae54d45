<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-23T21:28:03.274107+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/.venv/lib/python3.11/site-packages/sumo/tools/game/ramp/ramp.net.xml"/>
        <route-files value="/tmp/freeway-batch-7rj367rp/freeway-sumo-fg6mta0f/routes_v18_g0_f0.1_gneE2.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-7rj367rp/freeway-sumo-fg6mta0f/vtypes_v18_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/networks/ramp/rl/collisions/rl-ramp-s0-v18-g0-e0008.xml"/>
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
    <collision time="50.00" type="collision" lane="offramp_1" pos="19.59" collider="ego" victim="m2.3" colliderType="ego_policy" victimType="slow" colliderSpeed="17.00" victimSpeed="16.75" colliderFront="-176.08,54.47" colliderBack="-181.08,54.47" victimFront="-169.09,54.79" victimBack="-174.09,54.79"/>
</collisions>
