<?xml version="1.0" encoding="UTF-8"?>
<routes>
    <route id="main" edges="road"/>
    <flow id="m0" type="manual" route="main" begin="0" end="150" probability="0.166667" departLane="0" departPos="base" departSpeed="max"/>
    <flow id="m1" type="manual" route="main" begin="0" end="150" probability="0.166667" departLane="1" departPos="base" departSpeed="max"/>
    <flow id="m2" type="manual" route="main" begin="0" end="150" probability="0.166667" departLane="2" departPos="base" departSpeed="max"/>
</routes>
