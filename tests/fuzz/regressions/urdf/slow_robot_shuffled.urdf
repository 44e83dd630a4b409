<?xml version="1.0"?>
<robot name="playground_arm">
  <material name="robot_white"><color rgba="0.9 0.9 0.92 1"/></material>
  <material name="robot_grey"><color rgba="0.45 0.47 0.5 1"/></material>
  <material name="robot_dark"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="pad"><color rgba="0.25 0.22 0.2 1"/></material>
  <link name="base_link">
    <inertial><origin xyz="0 0 -0.3" rpy="0 0 0"/><mass value="20"/><inertia ixx="0.642667" ixy="0" ixz="0" iyy="0.642667" iyz="0" izz="0.0853333"/></inertial>
    <visual><origin xyz="0 0 -0.3" rpy="0 0 0"/><geometry><box size="0.16 0.16 0.6"/></geometry><material name="robot_grey"/></visual>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../robot/meshes/mount.obj"/></geometry><material name="robot_dark"/></visual>
    <collision><origin xyz="0 0 -0.3" rpy="0 0 0"/><geometry><box size="0.16 0.16 0.6"/></geometry></collision>
  </link>
  <link name="link1">
    <inertial><origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="3"/><inertia ixx="0.0196" ixy="0" ixz="0" iyy="0.0196" iyz="0" izz="0.0054"/></inertial>
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.26"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../robot/meshes/link1.obj"/></geometry><material name="robot_white"/></visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="150" velocity="2.5"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="2"/><inertia ixx="0.00338" ixy="0" ixz="0" iyy="0.00338" iyz="0" izz="0.00338"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../robot/meshes/joint_sphere.obj"/></geometry><material name="robot_grey"/></visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="150" velocity="2.5"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0 0 0.23" rpy="0 0 0"/><mass value="2.5"/><inertia ixx="0.0228958" ixy="0" ixz="0" iyy="0.0228958" iyz="0" izz="0.003125"/></inertial>
    <collision><origin xyz="0 0 0.23" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.32"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../robot/meshes/upper_arm.obj"/></geometry><material name="robot_white"/></visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="150" velocity="2.5"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="0 0 0.22" rpy="0 0 0"/><mass value="2"/><inertia ixx="0.0180792" ixy="0" ixz="0" iyy="0.0180792" iyz="0" izz="0.002024"/></inertial>
    <collision><origin xyz="0 0 0.22" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.32"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../robot/meshes/forearm.obj"/></geometry><material name="robot_grey"/></visual>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0 0 0.44" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.9" effort="150" velocity="2.5"/>
  </joint>
  <link name="link5">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.8"/><inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0008"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../robot/meshes/wrist_sphere.obj"/></geometry><material name="robot_white"/></visual>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.42" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="50" velocity="3"/>
  </joint>
  <link name="link6">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="50" velocity="3"/>
  </joint>
  <link name="link7">
    <inertial><origin xyz="0 0 0.04" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.000466667" ixy="0" ixz="0" iyy="0.000466667" iyz="0" izz="0.0004"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../robot/meshes/flange_hull.obj"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="../robot/meshes/flange.obj"/></geometry><material name="robot_white"/></visual>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/><child link="link7"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="50" velocity="3"/>
  </joint>
  <link name="hand">
    <inertial><origin xyz="0 0 0.025" rpy="0 0 0"/><mass value="0.6"/><inertia ixx="0.000845" ixy="0" ixz="0" iyy="0.000205" iyz="0" izz="0.0008"/></inertial>
    <visual><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.04 0.12 0.05"/></geometry><material name="robot_grey"/></visual>
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.04 0.12 0.05"/></geometry></collision>
  </link>
  <joint name="hand_joint" type="fixed">
    <parent link="link7"/><child link="hand"
 />   <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <link name="finger_left">
    <inertial><origin xyz="0 0.008 0.035" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="2.14833e-05" ixy="0" ixz="0" iyy="2.17667e-05" iyz="0" izz="2.41667e-06"/></inertial>
    <visual><origin xyz="0 0.008 0.035" rpy="0 0 0"/><geometry><box size="0.018 0.016 0.07"/></geometry><material name="pad"/></visual>
    <collision><origin xyz="0 0.008 0.035" rpy="0 0 0"/><geometry><box size="0.018 0.016 0.07"/></geometry></collision>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand"/><child link="finger_left"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.045" effort="40" velocity="0.3"/>
  </joint>
  <link name="finger_right">
    <inertial><origin xyz="0 -0.008 0.035" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="2.14833e-05" ixy="0" ixz="0" iyy="2.17667e-05" iyz="0" izz="2.41667e-06"/></inertial>
    <visual><origin xyz="0 -0.008 0.035" rpy="0 0 0"/><geometry><box size="0.018 0.016 0.07"/></geometry><material name="pad"/></visual>
    <collision><origin xyz="0 -0.008 0.035" rpy="0 0 0"/><geometry><box size="0.018 0.016 0.07"/></geometry></collision>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand"/><child link="finger_right"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.045" effort="40" velocity="0.3"/>
  </joint>
</robot>
