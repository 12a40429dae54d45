<?xml version="1.0" encoding="UTF-8"?>
<!-- Demand for the north-east-bound carriageway of kotka_e18.net.xml (see README.md here):
     through traffic of the product's manual drivers (type="manual": the fast/slow mix,
     freeway scenario's slow speed and sigma apply), plus traffic that leaves at the exit and
     joins from the on-ramp. Those two change lanes to reach the ramp or leave the acceleration
     lane, so they get their own vType with SUMO's default lane-change model (the manual drivers
     make no strategic changes). -->
<routes>
  <vType id="merging" maxSpeed="22" speedDev="0" sigma="0" minGap="2"/>
  <flow id="through" type="manual" begin="0" end="400" vehsPerHour="1000" from="37952515#0"
        to="37952515#2" departLane="random" departSpeed="max"/>
  <flow id="exit" type="merging" begin="0" end="400" vehsPerHour="200" from="37952515#0"
        to="39699618" departLane="0" departSpeed="max"/>
  <flow id="onramp" type="merging" begin="0" end="400" vehsPerHour="300" from="33042891"
        to="37952515#2" departLane="0" departSpeed="max"/>
</routes>
