<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="road" from="start" to="end" numLanes="3" speed="33.33" width="3.20"/>
</edges>
