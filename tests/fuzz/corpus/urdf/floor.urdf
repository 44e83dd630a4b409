<?xml version="1.0"?>
<robot name="playground_floor">
  <material name="floor"><color rgba="0.55 0.57 0.6 1"/></material>
  <link name="floor">
    <inertial><origin xyz="0 0 -0.025" rpy="0 0 0"/><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="0 0 -0.025" rpy="0 0 0"/><geometry><box size="20 20 0.05"/></geometry><material name="floor"/></visual>
    <collision><origin xyz="0 0 -0.025" rpy="0 0 0"/><geometry><box size="20 20 0.05"/></geometry></collision>
  </link>
</robot>
