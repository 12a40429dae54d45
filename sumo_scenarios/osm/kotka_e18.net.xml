<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T04:49:01.328787+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <osm-files value="kotka_e18.osm"/>
    </input>

    <output>
        <output-file value="kotka_e18.net.xml"/>
    </output>

    <projection>
        <proj.utm value="true"/>
    </projection>

    <processing>
        <geometry.remove value="true"/>
    </processing>

    <ramp_guessing>
        <ramps.guess value="true"/>
    </ramp_guessing>

    <edge_removal>
        <keep-edges.by-type value="highway.motorway,highway.motorway_link,highway.trunk,highway.trunk_link"/>
        <remove-edges.isolated value="true"/>
    </edge_removal>

    <junctions>
        <junctions.join value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-497006.09,-6709339.12" convBoundary="0.00,0.00,1270.16,1850.85" origBoundary="26.945466,60.520118,26.968586,60.536744" projParameter="+proj=utm +zone=35 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <type id="highway.motorway" priority="14" numLanes="2" speed="39.44" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.motorway_link" priority="9" numLanes="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>

    <edge id=":33042885#1-AddedOffRampNode_0" function="internal">
        <lane id=":33042885#1-AddedOffRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.27" shape="291.98,444.28 290.25,442.45 288.51,441.73 286.76,441.01 285.03,439.18"/>
        <lane id=":33042885#1-AddedOffRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.27" shape="291.98,444.28 287.75,437.49"/>
        <lane id=":33042885#1-AddedOffRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.27" shape="294.70,442.58 290.46,435.80"/>
    </edge>
    <edge id=":33042885#1-AddedOnRampNode_0" function="internal">
        <lane id=":33042885#1-AddedOnRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.00" shape="557.85,875.14 553.64,868.34"/>
        <lane id=":33042885#1-AddedOnRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.00" shape="560.57,873.46 556.37,866.66"/>
    </edge>
    <edge id=":372554093_0" function="internal">
        <lane id=":372554093_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="30.83" length="2.83" shape="234.96,358.95 233.41,356.57"/>
    </edge>
    <edge id=":372554093_1" function="internal">
        <lane id=":372554093_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="3.02" shape="237.67,357.25 236.10,354.75"/>
        <lane id=":372554093_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="3.02" shape="240.39,355.56 238.75,352.95"/>
    </edge>
    <edge id=":372554142_0" function="internal">
        <lane id=":372554142_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="30.83" length="3.01" shape="390.33,561.42 391.88,564.00"/>
    </edge>
    <edge id=":372554142_1" function="internal">
        <lane id=":372554142_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="3.00" shape="387.58,563.12 389.15,565.67"/>
        <lane id=":372554142_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="3.00" shape="384.86,564.81 386.43,567.35"/>
    </edge>
    <edge id=":372554172_0" function="internal">
        <lane id=":372554172_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="30.83" length="3.09" shape="612.73,923.18 614.40,925.78"/>
    </edge>
    <edge id=":372554172_1" function="internal">
        <lane id=":372554172_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="3.12" shape="609.99,924.84 611.61,927.49"/>
        <lane id=":372554172_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="3.12" shape="607.25,926.50 608.88,929.17"/>
    </edge>
    <edge id=":372554181_0" function="internal">
        <lane id=":372554181_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="30.83" length="3.13" shape="606.05,960.02 604.52,957.30"/>
    </edge>
    <edge id=":372554181_1" function="internal">
        <lane id=":372554181_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="3.12" shape="608.88,958.29 607.25,955.62"/>
        <lane id=":372554181_1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="3.12" shape="611.61,956.61 609.98,953.95"/>
    </edge>
    <edge id=":37952515#1-AddedOffRampNode_0" function="internal">
        <lane id=":37952515#1-AddedOffRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.27" shape="556.54,837.42 558.26,839.25 560.00,839.98 561.75,840.71 563.47,842.54"/>
        <lane id=":37952515#1-AddedOffRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.27" shape="556.54,837.42 560.75,844.22"/>
        <lane id=":37952515#1-AddedOffRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.27" shape="553.82,839.10 558.02,845.90"/>
    </edge>
    <edge id=":37952515#1-AddedOnRampNode_0" function="internal">
        <lane id=":37952515#1-AddedOnRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.00" shape="438.64,646.19 442.83,653.01"/>
        <lane id=":37952515#1-AddedOnRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="8.00" shape="435.91,647.87 440.10,654.68"/>
    </edge>
    <edge id=":39699603#0-AddedOffRampNode_0" function="internal">
        <lane id=":39699603#0-AddedOffRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="8.44" shape="33.67,177.81 31.88,179.57 31.17,181.24 30.60,183.06 29.22,185.28"/>
        <lane id=":39699603#0-AddedOffRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="8.44" shape="33.67,177.81 31.66,179.11 30.22,179.93 28.91,180.89 27.29,182.60"/>
    </edge>
    <edge id=":476002889_0" function="internal">
        <lane id=":476002889_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="2.59" shape="42.72,265.77 44.32,267.81"/>
    </edge>
    <edge id=":476002889_1" function="internal">
        <lane id=":476002889_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="2.85" shape="40.12,267.64 41.86,269.90"/>
    </edge>
    <edge id=":876232652_0" function="internal">
        <lane id=":876232652_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="7.27" shape="316.28,165.77 315.66,163.79 314.83,162.57 313.92,161.38 313.03,159.47"/>
        <lane id=":876232652_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="7.27" shape="316.28,165.77 316.13,163.60 316.36,162.07 316.49,160.57 316.07,158.47"/>
    </edge>

    <edge id="237396104" from="476002889" to="2453037400" priority="9" type="highway.motorway_link" spreadType="center" shape="43.49,266.83 53.16,278.19 60.59,280.49 68.18,280.49 81.07,276.47">
        <lane id="237396104_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="42.51" shape="44.32,267.81 53.16,278.19 60.59,280.49 68.18,280.49 81.07,276.47"/>
    </edge>
    <edge id="33042885#0" from="372554304" to="372554181" priority="14" type="highway.motorway" spreadType="center" shape="1258.19,1850.85 1152.64,1738.09 1112.74,1693.42 1006.87,1565.55 952.19,1493.84 892.24,1409.33 835.26,1323.18 780.32,1235.38 695.27,1095.72 609.43,956.12">
        <lane id="33042885#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="1106.85" shape="1257.02,1851.94 1151.46,1739.17 1111.53,1694.46 1005.62,1566.55 950.90,1494.79 890.92,1410.23 833.91,1324.05 778.96,1236.22 693.91,1096.56 608.88,958.29"/>
        <lane id="33042885#0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="1106.85" shape="1259.36,1849.76 1153.82,1737.01 1113.95,1692.38 1008.12,1564.55 953.48,1492.89 893.56,1408.43 836.61,1322.31 781.68,1234.54 696.63,1094.88 611.61,956.61"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="33042885#1" from="33042885#1-AddedOnRampNode" to="33042885#1-AddedOffRampNode" priority="14" type="highway.motorway" spreadType="center" shape="557.11,870.90 478.50,743.63 417.03,643.65 358.63,548.06 291.22,440.04">
        <lane id="33042885#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="498.30" shape="553.64,868.34 477.14,744.47 415.67,644.49 357.27,548.90 291.98,444.28"/>
        <lane id="33042885#1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="498.30" shape="556.37,866.66 479.86,742.79 418.39,642.81 359.99,547.22 294.70,442.58"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="33042885#1-AddedOffRampEdge" from="33042885#1-AddedOffRampNode" to="372554093" priority="14" type="highway.motorway" spreadType="center" shape="289.86,440.88 236.92,356.05">
        <lane id="33042885#1-AddedOffRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.58" shape="285.03,439.18 234.96,358.95"/>
        <lane id="33042885#1-AddedOffRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.58" shape="287.75,437.49 237.67,357.25"/>
        <lane id="33042885#1-AddedOffRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.58" shape="290.46,435.80 240.39,355.56"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="33042885#1-AddedOnRampEdge" from="372554181" to="33042885#1-AddedOnRampNode" priority="14" type="highway.motorway" spreadType="center" shape="608.07,956.96 565.00,886.72 555.75,871.74">
        <lane id="33042885#1-AddedOnRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.43" acceleration="1" shape="604.52,957.30 562.27,888.39 555.13,876.83"/>
        <lane id="33042885#1-AddedOnRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.43" shape="607.25,955.62 565.00,886.72 557.85,875.14"/>
        <lane id="33042885#1-AddedOnRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.43" shape="609.98,953.95 567.72,885.04 560.57,873.46"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="33042885#2" from="372554093" to="372554061" priority="14" type="highway.motorway" spreadType="center" shape="238.28,355.20 170.83,249.12 120.73,169.48 63.22,79.11">
        <lane id="33042885#2_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="325.32" shape="236.10,354.75 169.48,249.98 119.38,170.34 61.87,79.97"/>
        <lane id="33042885#2_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="325.32" shape="238.75,352.95 172.18,248.26 122.08,168.62 64.57,78.25"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="33042891" from="372554346" to="372554142" priority="9" type="highway.motorway_link" spreadType="center" shape="284.12,97.94 313.02,130.12 321.17,144.45 327.81,163.59 330.15,185.47 328.36,205.11 316.38,246.50 302.49,295.42 299.04,318.64 297.92,340.03 300.28,373.74 306.88,404.65 322.53,446.45 391.10,562.73">
        <lane id="33042891_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="504.06" shape="284.12,97.94 313.02,130.12 321.17,144.45 327.81,163.59 330.15,185.47 328.36,205.11 316.38,246.50 302.49,295.42 299.04,318.64 297.92,340.03 300.28,373.74 306.88,404.65 322.53,446.45 390.33,561.42"/>
    </edge>
    <edge id="37952515#0" from="372554078" to="372554142" priority="14" type="highway.motorway" spreadType="center" shape="64.72,53.30 277.13,387.98 387.01,565.24">
        <lane id="37952515#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="537.04" shape="101.65,108.51 278.49,387.13 387.58,563.12"/>
        <lane id="37952515#0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="537.04" shape="98.95,110.22 275.77,388.83 384.86,564.81"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="37952515#1" from="37952515#1-AddedOnRampNode" to="37952515#1-AddedOffRampNode" priority="14" type="highway.motorway" spreadType="center" shape="439.37,650.44 491.33,734.99 557.28,841.66">
        <lane id="37952515#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="216.65" shape="442.83,653.01 492.69,734.15 556.54,837.42"/>
        <lane id="37952515#1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="216.65" shape="440.10,654.68 489.97,735.83 553.82,839.10"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="37952515#1-AddedOffRampEdge" from="37952515#1-AddedOffRampNode" to="372554172" priority="14" type="highway.motorway" spreadType="center" shape="558.64,840.82 580.95,876.90 610.79,926.16">
        <lane id="37952515#1-AddedOffRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.47" shape="563.47,842.54 583.68,875.23 612.73,923.18"/>
        <lane id="37952515#1-AddedOffRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.47" shape="560.75,844.22 580.95,876.90 609.99,924.84"/>
        <lane id="37952515#1-AddedOffRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.47" shape="558.02,845.90 578.23,878.58 607.25,926.50"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="37952515#1-AddedOnRampEdge" from="372554142" to="37952515#1-AddedOnRampNode" priority="14" type="highway.motorway" spreadType="center" shape="388.37,564.40 440.73,649.60">
        <lane id="37952515#1-AddedOnRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.51" acceleration="1" shape="391.88,564.00 441.36,644.52"/>
        <lane id="37952515#1-AddedOnRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.51" shape="389.15,565.67 438.64,646.19"/>
        <lane id="37952515#1-AddedOnRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="94.51" shape="386.43,567.35 435.91,647.87"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="37952515#2" from="372554172" to="372554297" priority="14" type="highway.motorway" spreadType="center" shape="609.42,926.99 848.97,1315.98 889.51,1377.86 937.88,1447.63 988.13,1515.69 1045.44,1589.62 1111.80,1668.42 1199.02,1765.16 1270.16,1840.78">
        <lane id="37952515#2_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="1129.37" shape="611.61,927.49 850.32,1315.12 890.84,1376.97 939.18,1446.70 989.41,1514.72 1046.68,1588.61 1113.01,1667.37 1200.20,1764.08 1271.33,1839.68"/>
        <lane id="37952515#2_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="39.44" length="1129.37" shape="608.88,929.17 847.62,1316.84 888.18,1378.75 936.58,1448.56 986.85,1516.66 1044.20,1590.63 1110.59,1669.47 1197.84,1766.24 1268.99,1841.88"/>
        <param key="ref" value="7;15"/>
    </edge>
    <edge id="39699603#0" from="372554093" to="39699603#0-AddedOffRampNode" priority="9" type="highway.motorway_link" spreadType="center" shape="234.21,357.74 182.56,281.65 139.84,225.00 125.24,208.07 110.83,194.38 96.75,183.49 84.44,176.06 71.98,171.18 60.90,169.53 50.28,170.03 38.25,174.52 30.42,180.14">
        <lane id="39699603#0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="289.61" shape="233.41,356.57 182.56,281.65 139.84,225.00 125.24,208.07 110.83,194.38 96.75,183.49 84.44,176.06 71.98,171.18 60.90,169.53 50.28,170.03 38.25,174.52 33.67,177.81"/>
    </edge>
    <edge id="39699603#0-AddedOffRampEdge" from="39699603#0-AddedOffRampNode" to="476002889" priority="9" type="highway.motorway_link" spreadType="center" shape="31.35,181.44 28.86,183.22 22.66,190.61 18.55,201.87 17.03,215.97 19.03,228.35 22.94,239.74 30.86,252.05 42.19,267.76">
        <lane id="39699603#0-AddedOffRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="92.16" shape="29.22,185.28 24.06,191.43 20.12,202.24 18.65,215.93 20.59,227.96 24.39,239.03 32.19,251.15 42.72,265.77"/>
        <lane id="39699603#0-AddedOffRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="92.16" shape="27.29,182.60 21.25,189.80 16.98,201.51 15.42,216.01 17.47,228.74 21.49,240.44 29.54,252.95 40.12,267.64"/>
    </edge>
    <edge id="39699603#1" from="476002889" to="894396076" priority="9" type="highway.motorway_link" spreadType="center" shape="40.89,268.70 57.40,288.95 62.69,294.43 66.93,303.29 56.35,301.62 49.57,295.20 43.93,289.15 24.11,265.38 13.59,248.61 4.83,228.54 1.80,210.65 1.76,190.95 3.79,171.86 7.14,153.84 13.21,126.03 16.73,103.20 17.69,79.83 15.92,57.76 11.51,33.62 6.12,15.49 0.00,0.00">
        <lane id="39699603#1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="375.56" shape="41.86,269.90 57.40,288.95 62.69,294.43 66.93,303.29 56.35,301.62 49.57,295.20 43.93,289.15 24.11,265.38 13.59,248.61 4.83,228.54 1.80,210.65 1.76,190.95 3.79,171.86 7.14,153.84 13.21,126.03 16.73,103.20 17.69,79.83 15.92,57.76 11.51,33.62 6.12,15.49 0.00,0.00"/>
    </edge>
    <edge id="39699618" from="372554172" to="476003115" priority="9" type="highway.motorway_link" spreadType="center" shape="613.53,924.50 700.14,1050.76 751.35,1107.36 807.14,1165.50 835.72,1196.25 880.09,1252.59 886.24,1261.39 891.29,1268.62">
        <lane id="39699618_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="441.72" shape="614.40,925.78 700.14,1050.76 751.35,1107.36 807.14,1165.50 835.72,1196.25 880.09,1252.59 886.24,1261.39 891.29,1268.62"/>
    </edge>
    <edge id="39855163" from="477826225" to="372554181" priority="9" type="highway.motorway_link" spreadType="center" shape="798.48,1318.78 793.13,1318.12 790.73,1317.38 788.12,1315.09 785.24,1309.56 778.63,1296.83 772.26,1284.57 707.56,1160.03 605.34,958.63">
        <lane id="39855163_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="410.41" shape="798.48,1318.78 793.13,1318.12 790.73,1317.38 788.12,1315.09 785.24,1309.56 778.63,1296.83 772.26,1284.57 707.56,1160.03 606.05,960.02"/>
    </edge>
    <edge id="491948561" from="876232652" to="2453037388" priority="9" type="highway.motorway_link" spreadType="center" shape="315.65,162.31 311.87,150.83 307.81,142.71 296.59,128.96 274.61,107.87">
        <lane id="491948561_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="65.85" shape="313.03,159.47 310.39,151.44 306.46,143.58 295.41,130.05 273.50,109.02"/>
        <lane id="491948561_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="65.85" shape="316.07,158.47 313.35,150.22 309.16,141.84 297.77,127.87 275.72,106.72"/>
    </edge>
    <edge id="74057321" from="372554078" to="876232652" priority="9" type="highway.motorway_link" spreadType="center" shape="64.72,53.30 112.52,117.58 135.70,152.13 163.63,186.61 182.58,207.88 206.78,226.05 232.65,239.36 253.22,244.79 271.55,244.80 292.18,236.72 307.88,220.46 314.47,205.16 316.97,196.22 318.69,185.75 317.81,174.21 315.65,162.31">
        <lane id="74057321_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="328.52" shape="104.38,106.63 112.52,117.58 135.70,152.13 163.63,186.61 182.58,207.88 206.78,226.05 232.65,239.36 253.22,244.79 271.55,244.80 292.18,236.72 307.88,220.46 314.47,205.16 316.97,196.22 318.69,185.75 317.81,174.21 316.28,165.77"/>
    </edge>

    <junction id="2453037388" type="dead_end" x="274.61" y="107.87" incLanes="491948561_0 491948561_1" intLanes="" shape="272.39,110.18 276.83,105.56"/>
    <junction id="2453037400" type="dead_end" x="81.07" y="276.47" incLanes="237396104_0" intLanes="" shape="80.59,274.94 81.55,278.00"/>
    <junction id="33042885#1-AddedOffRampNode" type="priority" x="291.22" y="440.04" incLanes="33042885#1_0 33042885#1_1" intLanes=":33042885#1-AddedOffRampNode_0_0 :33042885#1-AddedOffRampNode_0_1 :33042885#1-AddedOffRampNode_0_2" shape="290.62,445.12 296.05,441.74 291.82,434.95 283.67,440.03 285.98,442.16 288.31,442.99 289.48,443.73">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="33042885#1-AddedOnRampNode" type="priority" x="557.11" y="870.90" incLanes="33042885#1-AddedOnRampEdge_0 33042885#1-AddedOnRampEdge_1 33042885#1-AddedOnRampEdge_2" intLanes=":33042885#1-AddedOnRampNode_0_0 :33042885#1-AddedOnRampNode_0_1" shape="553.76,877.67 561.93,872.62 557.73,865.82 552.28,869.18 553.17,872.19 552.88,874.65 553.03,876.02">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="372554061" type="dead_end" x="63.22" y="79.11" incLanes="33042885#2_0 33042885#2_1" intLanes="" shape="60.52,80.83 65.92,77.39"/>
    <junction id="372554078" type="dead_end" x="64.72" y="53.30" incLanes="" intLanes="" shape="97.60,111.08 103.01,107.65 103.10,107.59 105.66,105.68"/>
    <junction id="372554093" type="priority" x="238.28" y="355.20" incLanes="33042885#1-AddedOffRampEdge_0 33042885#1-AddedOffRampEdge_1 33042885#1-AddedOffRampEdge_2" intLanes=":372554093_0_0 :372554093_1_0 :372554093_1_1" shape="233.60,359.79 241.75,354.71 240.07,352.05 232.09,357.47">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="372554142" type="priority" x="387.01" y="565.24" incLanes="33042891_0 37952515#0_0 37952515#0_1" intLanes=":372554142_0_0 :372554142_1_0 :372554142_1_1" shape="385.07,568.19 393.24,563.16 391.69,560.57 383.50,565.65">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="372554172" type="priority" x="609.42" y="926.99" incLanes="37952515#1-AddedOffRampEdge_0 37952515#1-AddedOffRampEdge_1 37952515#1-AddedOffRampEdge_2" intLanes=":372554172_0_0 :372554172_1_0 :372554172_1_1" shape="607.52,930.01 612.97,926.66 613.08,926.68 615.72,924.87 614.09,922.35 605.88,927.33">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="372554181" type="priority" x="609.43" y="956.12" incLanes="39855163_0 33042885#0_0 33042885#0_1" intLanes=":372554181_0_0 :372554181_1_0 :372554181_1_1" shape="604.62,960.75 607.47,959.30 607.52,959.12 612.97,955.77 611.34,953.11 603.16,958.13">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="372554297" type="dead_end" x="1270.16" y="1840.78" incLanes="37952515#2_0 37952515#2_1" intLanes="" shape="1272.49,1838.59 1267.83,1842.97"/>
    <junction id="372554304" type="dead_end" x="1258.19" y="1850.85" incLanes="" intLanes="" shape="1260.53,1848.66 1255.85,1853.04"/>
    <junction id="372554346" type="dead_end" x="284.12" y="97.94" incLanes="" intLanes="" shape="282.93,99.01 285.31,96.87"/>
    <junction id="37952515#1-AddedOffRampNode" type="priority" x="557.28" y="841.66" incLanes="37952515#1_0 37952515#1_1" intLanes=":37952515#1-AddedOffRampNode_0_0 :37952515#1-AddedOffRampNode_0_1 :37952515#1-AddedOffRampNode_0_2" shape="556.66,846.74 564.83,841.70 562.53,839.55 560.20,838.72 559.04,837.97 557.90,836.57 552.46,839.94">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="37952515#1-AddedOnRampNode" type="priority" x="439.37" y="650.44" incLanes="37952515#1-AddedOnRampEdge_0 37952515#1-AddedOnRampEdge_1 37952515#1-AddedOnRampEdge_2" intLanes=":37952515#1-AddedOnRampNode_0_0 :37952515#1-AddedOnRampNode_0_1" shape="438.74,655.52 444.19,652.17 443.31,649.15 443.61,646.70 443.46,645.33 442.73,643.68 434.55,648.71">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="39699603#0-AddedOffRampNode" type="priority" x="30.42" y="180.14" incLanes="39699603#0_0" intLanes=":39699603#0-AddedOffRampNode_0_0 :39699603#0-AddedOffRampNode_0_1" shape="34.60,179.11 32.73,176.51 30.20,178.09 29.27,178.61 28.40,179.19 27.46,180.01 26.32,181.26 30.19,186.61 31.79,183.75 32.12,182.56 32.51,181.44 33.24,180.31">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="476002889" type="priority" x="40.89" y="268.70" incLanes="39699603#0-AddedOffRampEdge_0 39699603#0-AddedOffRampEdge_1" intLanes=":476002889_0_0 :476002889_1_0" shape="40.65,270.93 45.54,266.77 44.02,264.83 38.83,268.57">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="476003115" type="dead_end" x="891.29" y="1268.62" incLanes="39699618_0" intLanes="" shape="892.60,1267.70 889.98,1269.54"/>
    <junction id="477826225" type="dead_end" x="798.48" y="1318.78" incLanes="" intLanes="" shape="798.68,1317.19 798.28,1320.37"/>
    <junction id="876232652" type="priority" x="315.65" y="162.31" incLanes="74057321_0" intLanes=":876232652_0_0 :876232652_0_1" shape="314.70,166.06 317.85,165.49 317.75,162.69 317.91,161.68 318.03,160.68 317.97,159.51 317.59,157.96 311.51,159.97 312.68,162.25 313.28,162.97 313.84,163.70 314.33,164.66">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="894396076" type="dead_end" x="0.00" y="0.00" incLanes="39699603#1_0" intLanes="" shape="-1.49,0.59 1.49,-0.59"/>

    <connection from="33042885#0" to="33042885#1-AddedOnRampEdge" fromLane="0" toLane="1" via=":372554181_1_0" dir="s" state="M"/>
    <connection from="33042885#0" to="33042885#1-AddedOnRampEdge" fromLane="1" toLane="2" via=":372554181_1_1" dir="s" state="M"/>
    <connection from="33042885#1" to="33042885#1-AddedOffRampEdge" fromLane="0" toLane="0" via=":33042885#1-AddedOffRampNode_0_0" dir="s" state="M"/>
    <connection from="33042885#1" to="33042885#1-AddedOffRampEdge" fromLane="0" toLane="1" via=":33042885#1-AddedOffRampNode_0_1" dir="s" state="M"/>
    <connection from="33042885#1" to="33042885#1-AddedOffRampEdge" fromLane="1" toLane="2" via=":33042885#1-AddedOffRampNode_0_2" dir="s" state="M"/>
    <connection from="33042885#1-AddedOffRampEdge" to="39699603#0" fromLane="0" toLane="0" via=":372554093_0_0" dir="s" state="M"/>
    <connection from="33042885#1-AddedOffRampEdge" to="33042885#2" fromLane="1" toLane="0" via=":372554093_1_0" dir="s" state="M"/>
    <connection from="33042885#1-AddedOffRampEdge" to="33042885#2" fromLane="2" toLane="1" via=":372554093_1_1" dir="s" state="M"/>
    <connection from="33042885#1-AddedOnRampEdge" to="33042885#1" fromLane="1" toLane="0" via=":33042885#1-AddedOnRampNode_0_0" dir="s" state="M"/>
    <connection from="33042885#1-AddedOnRampEdge" to="33042885#1" fromLane="2" toLane="1" via=":33042885#1-AddedOnRampNode_0_1" dir="s" state="M"/>
    <connection from="33042891" to="37952515#1-AddedOnRampEdge" fromLane="0" toLane="0" via=":372554142_0_0" dir="s" state="M"/>
    <connection from="37952515#0" to="37952515#1-AddedOnRampEdge" fromLane="0" toLane="1" via=":372554142_1_0" dir="s" state="M"/>
    <connection from="37952515#0" to="37952515#1-AddedOnRampEdge" fromLane="1" toLane="2" via=":372554142_1_1" dir="s" state="M"/>
    <connection from="37952515#1" to="37952515#1-AddedOffRampEdge" fromLane="0" toLane="0" via=":37952515#1-AddedOffRampNode_0_0" dir="s" state="M"/>
    <connection from="37952515#1" to="37952515#1-AddedOffRampEdge" fromLane="0" toLane="1" via=":37952515#1-AddedOffRampNode_0_1" dir="s" state="M"/>
    <connection from="37952515#1" to="37952515#1-AddedOffRampEdge" fromLane="1" toLane="2" via=":37952515#1-AddedOffRampNode_0_2" dir="s" state="M"/>
    <connection from="37952515#1-AddedOffRampEdge" to="39699618" fromLane="0" toLane="0" via=":372554172_0_0" dir="s" state="M"/>
    <connection from="37952515#1-AddedOffRampEdge" to="37952515#2" fromLane="1" toLane="0" via=":372554172_1_0" dir="s" state="M"/>
    <connection from="37952515#1-AddedOffRampEdge" to="37952515#2" fromLane="2" toLane="1" via=":372554172_1_1" dir="s" state="M"/>
    <connection from="37952515#1-AddedOnRampEdge" to="37952515#1" fromLane="1" toLane="0" via=":37952515#1-AddedOnRampNode_0_0" dir="s" state="M"/>
    <connection from="37952515#1-AddedOnRampEdge" to="37952515#1" fromLane="2" toLane="1" via=":37952515#1-AddedOnRampNode_0_1" dir="s" state="M"/>
    <connection from="39699603#0" to="39699603#0-AddedOffRampEdge" fromLane="0" toLane="0" via=":39699603#0-AddedOffRampNode_0_0" dir="s" state="M"/>
    <connection from="39699603#0" to="39699603#0-AddedOffRampEdge" fromLane="0" toLane="1" via=":39699603#0-AddedOffRampNode_0_1" dir="s" state="M"/>
    <connection from="39699603#0-AddedOffRampEdge" to="237396104" fromLane="0" toLane="0" via=":476002889_0_0" dir="s" state="M"/>
    <connection from="39699603#0-AddedOffRampEdge" to="39699603#1" fromLane="1" toLane="0" via=":476002889_1_0" dir="s" state="M"/>
    <connection from="39855163" to="33042885#1-AddedOnRampEdge" fromLane="0" toLane="0" via=":372554181_0_0" dir="s" state="M"/>
    <connection from="74057321" to="491948561" fromLane="0" toLane="0" via=":876232652_0_0" dir="s" state="M"/>
    <connection from="74057321" to="491948561" fromLane="0" toLane="1" via=":876232652_0_1" dir="s" state="M"/>

    <connection from=":33042885#1-AddedOffRampNode_0" to="33042885#1-AddedOffRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":33042885#1-AddedOffRampNode_0" to="33042885#1-AddedOffRampEdge" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":33042885#1-AddedOffRampNode_0" to="33042885#1-AddedOffRampEdge" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":33042885#1-AddedOnRampNode_0" to="33042885#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":33042885#1-AddedOnRampNode_0" to="33042885#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":372554093_0" to="39699603#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":372554093_1" to="33042885#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":372554093_1" to="33042885#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":372554142_0" to="37952515#1-AddedOnRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":372554142_1" to="37952515#1-AddedOnRampEdge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":372554142_1" to="37952515#1-AddedOnRampEdge" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":372554172_0" to="39699618" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":372554172_1" to="37952515#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":372554172_1" to="37952515#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":372554181_0" to="33042885#1-AddedOnRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":372554181_1" to="33042885#1-AddedOnRampEdge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":372554181_1" to="33042885#1-AddedOnRampEdge" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":37952515#1-AddedOffRampNode_0" to="37952515#1-AddedOffRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":37952515#1-AddedOffRampNode_0" to="37952515#1-AddedOffRampEdge" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":37952515#1-AddedOffRampNode_0" to="37952515#1-AddedOffRampEdge" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":37952515#1-AddedOnRampNode_0" to="37952515#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":37952515#1-AddedOnRampNode_0" to="37952515#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":39699603#0-AddedOffRampNode_0" to="39699603#0-AddedOffRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":39699603#0-AddedOffRampNode_0" to="39699603#0-AddedOffRampEdge" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":476002889_0" to="237396104" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":476002889_1" to="39699603#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":876232652_0" to="491948561" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":876232652_0" to="491948561" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
