<?xml version="1.0"?>
<!-- Hand-derived test case: a planar arm, two revolute joints about z, links 1.0 m and 0.5 m. -->
<robot name="planar_2link">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="2.0" velocity="3.0" effort="10"/>
  </joint>
  <link name="link1">
    <inertial><mass value="2.0"/><origin xyz="0.5 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.8"/></geometry></collision>
    <collision><origin xyz="0.9 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="0.1 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit velocity="4.0" effort="10"/>
  </joint>
  <link name="link2">
    <inertial><mass value="1.0"/><origin xyz="0.25 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0.4 0 0"/><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/><child link="tip"/><origin xyz="0.5 0 0"/>
  </joint>
  <link name="tip"/>
  <joint name="slider" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0 0 -0.5"/><axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="0.4" velocity="0.5" effort="10"/>
  </joint>
  <link name="carriage">
    <inertial><mass value="1.0"/><origin xyz="0 0 0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
</robot>
