<?xml version="1.0"?>
<robot name="playground_block">
  <material name="block"><color rgba="1 0.55 0.05 1"/></material>
  <link name="block">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.15"/><inertia ixx="6.25e-05" ixy="0" ixz="0" iyy="0.00015625" iyz="0" izz="0.00015625"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.1 0.05 0.05"/></geometry><material name="block"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.1 0.05 0.05"/></geometry></collision>
  </link>
</robot>
