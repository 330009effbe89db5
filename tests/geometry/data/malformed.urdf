<?xml version="1.0"?>
<robot name="broken">
  <link name="a"/>
  <joint name="j" type="revolute">
    <parent link="a"/>
    <!-- child link missing and the element is not closed
</robot>
