<?xml version="1.0"?>
<robot name="missing_mesh">
  <link name="base"/>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <link name="arm">
    <collision><geometry><mesh filename="meshes/no_such_mesh.stl"/></geometry></collision>
  </link>
</robot>
