<?xml version="1.0"?>
<robot name="package_mesh">
  <link name="base"/>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <link name="arm">
    <collision><geometry>
      <mesh filename="package://talos/meshes/arm/arm_1_collision.STL" scale="1 -1 1"/>
    </geometry></collision>
  </link>
</robot>
