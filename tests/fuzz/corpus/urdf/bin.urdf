<?xml version="1.0"?>
<robot name="playground_bin">
  <material name="bin"><color rgba="0.25 0.27 0.3 1"/></material>
  <link name="bin">
    <inertial><origin xyz="0 0 0.005" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.00240417" ixy="0" ixz="0" iyy="0.00240417" iyz="0" izz="0.0048"/></inertial>
    <collision><origin xyz="0 0 0.005" rpy="0 0 0"/><geometry><box size="0.24 0.24 0.01"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../bin/meshes/bin.obj"/></geometry><material name="bin"/></visual>
  </link>
  <link name="bin_wall_left">
    <inertial><origin xyz="-0.115 0 0.13" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.0048" ixy="0" ixz="0" iyy="0.00240417" iyz="0" izz="0.00240417"/></inertial>
    <collision><origin xyz="-0.115 0 0.13" rpy="0 0 0"/><geometry><box size="0.01 0.24 0.24"/></geometry></collision>
  </link>
  <joint name="bin_wall_left_fix" type="fixed">
    <parent link="bin"/><child link="bin_wall_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bin_wall_right">
    <inertial><origin xyz="0.115 0 0.13" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.0048" ixy="0" ixz="0" iyy="0.00240417" iyz="0" izz="0.00240417"/></inertial>
    <collision><origin xyz="0.115 0 0.13" rpy="0 0 0"/><geometry><box size="0.01 0.24 0.24"/></geometry></collision>
  </link>
  <joint name="bin_wall_right_fix" type="fixed">
    <parent link="bin"/><child link="bin_wall_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bin_wall_front">
    <inertial><origin xyz="0 -0.115 0.13" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.00240417" ixy="0" ixz="0" iyy="0.00441667" iyz="0" izz="0.00202083"/></inertial>
    <collision><origin xyz="0 -0.115 0.13" rpy="0 0 0"/><geometry><box size="0.22 0.01 0.24"/></geometry></collision>
  </link>
  <joint name="bin_wall_front_fix" type="fixed">
    <parent link="bin"/><child link="bin_wall_front"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bin_wall_back">
    <inertial><origin xyz="0 0.115 0.13" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.00240417" ixy="0" ixz="0" iyy="0.00441667" iyz="0" izz="0.00202083"/></inertial>
    <collision><origin xyz="0 0.115 0.13" rpy="0 0 0"/><geometry><box size="0.22 0.01 0.24"/></geometry></collision>
  </link>
  <joint name="bin_wall_back_fix" type="fixed">
    <parent link="bin"/><child link="bin_wall_back"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
