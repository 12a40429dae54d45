<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-24T02:49:18.255540+00:00 by Eclipse SUMO libsumo 1.28.0
<libsumoConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/libsumoConfiguration.xsd">

    <input>
        <net-file value="/work/main/.venv/lib/python3.11/site-packages/sumo/tools/game/ramp/ramp.net.xml"/>
        <route-files value="/tmp/freeway-batch-3jqdr1dz/freeway-sumo-3sbnp3v_/routes_v18_g0_f0.1_gneE2.rou.xml"/>
        <additional-files value="/tmp/freeway-batch-3jqdr1dz/freeway-sumo-3sbnp3v_/vtypes_v18_g0_f0.1.add.xml"/>
    </input>

    <output>
        <collision-output value="/work/main/docs/results/networks-seed1/ramp/rl/collisions/rl-ramp-s1-v18-g0-e0009.xml"/>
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
        <seed value="675040711"/>
    </random_number>

</libsumoConfiguration>
-->

<collisions xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/collision_file.xsd">
    <collision time="54.20" type="side" lane="offramp_1" pos="45.69" collider="ego" victim="m0.3" colliderType="ego_policy" victimType="slow" colliderSpeed="19.00" victimSpeed="0.00" colliderFront="-149.98,55.11" colliderBack="-154.98,55.11" victimFront="-149.69,53.54" victimBack="-154.69,53.54"/>
</collisions>
