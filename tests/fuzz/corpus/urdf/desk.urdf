<?xml version="1.0"?>
<robot name="playground_desk">
  <material name="wood"><color rgba="0.72 0.56 0.4 1"/></material>
  <material name="cabinet"><color rgba="0.58 0.44 0.32 1"/></material>
  <material name="door"><color rgba="0.55 0.7 0.8 1"/></material>
  <material name="drawer"><color rgba="0.8 0.7 0.55 1"/></material>
  <material name="metal"><color rgba="0.3 0.3 0.33 1"/></material>
  <material name="button_red"><color rgba="0.85 0.1 0.1 1"/></material>
  <material name="button_green"><color rgba="0.1 0.75 0.15 1"/></material>
  <material name="button_blue"><color rgba="0.12 0.25 0.9 1"/></material>
  <material name="lamp_red"><color rgba="0.35 0.08 0.08 1"/></material>
  <material name="lamp_green"><color rgba="0.08 0.3 0.1 1"/></material>
  <material name="lamp_blue"><color rgba="0.08 0.12 0.35 1"/></material>
  <material name="housing"><color rgba="0.2 0.2 0.22 1"/></material>
  <link name="desk">
    <inertial><origin xyz="0 0 0.3" rpy="0 0 0"/><mass value="30"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><origin xyz="0 0.05 0.585" rpy="0 0 0"/><geometry><box size="1 0.5 0.03"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0.05 0.585" rpy="0 0 0"/><geometry><box size="1 0.5 0.03"/></geometry></collision>
  </link>
  <link name="leg0">
    <inertial><origin xyz="-0.47 -0.17 0.285" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0272833" ixy="0" ixz="0" iyy="0.0272833" iyz="0" izz="0.000416667"/></inertial>
    <visual><origin xyz="-0.47 -0.17 0.285" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.57"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="-0.47 -0.17 0.285" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.57"/></geometry></collision>
  </link>
  <joint name="leg0_fix" type="fixed">
    <parent link="desk"/><child link="leg0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="leg1">
    <inertial><origin xyz="0.47 -0.17 0.285" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0272833" ixy="0" ixz="0" iyy="0.0272833" iyz="0" izz="0.000416667"/></inertial>
    <visual><origin xyz="0.47 -0.17 0.285" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.57"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.47 -0.17 0.285" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.57"/></geometry></collision>
  </link>
  <joint name="leg1_fix" type="fixed">
    <parent link="desk"/><child link="leg1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="leg2">
    <inertial><origin xyz="-0.47 0.27 0.285" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0272833" ixy="0" ixz="0" iyy="0.0272833" iyz="0" izz="0.000416667"/></inertial>
    <visual><origin xyz="-0.47 0.27 0.285" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.57"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="-0.47 0.27 0.285" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.57"/></geometry></collision>
  </link>
  <joint name="leg2_fix" type="fixed">
    <parent link="desk"/><child link="leg2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="leg3">
    <inertial><origin xyz="0.47 0.27 0.285" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0272833" ixy="0" ixz="0" iyy="0.0272833" iyz="0" izz="0.000416667"/></inertial>
    <visual><origin xyz="0.47 0.27 0.285" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.57"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.47 0.27 0.285" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.57"/></geometry></collision>
  </link>
  <joint name="leg3_fix" type="fixed">
    <parent link="desk"/><child link="leg3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="housing_left">
    <inertial><origin xyz="0.0825 -0.02 0.5" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0124333" ixy="0" ixz="0" iyy="0.00165208" iyz="0" izz="0.0108188"/></inertial>
    <visual><origin xyz="0.0825 -0.02 0.5" rpy="0 0 0"/><geometry><box size="0.015 0.36 0.14"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.0825 -0.02 0.5" rpy="0 0 0"/><geometry><box size="0.015 0.36 0.14"/></geometry></collision>
  </link>
  <joint name="housing_left_fix" type="fixed">
    <parent link="desk"/><child link="housing_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="housing_right">
    <inertial><origin xyz="0.4375 -0.02 0.5" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0124333" ixy="0" ixz="0" iyy="0.00165208" iyz="0" izz="0.0108188"/></inertial>
    <visual><origin xyz="0.4375 -0.02 0.5" rpy="0 0 0"/><geometry><box size="0.015 0.36 0.14"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.4375 -0.02 0.5" rpy="0 0 0"/><geometry><box size="0.015 0.36 0.14"/></geometry></collision>
  </link>
  <joint name="housing_right_fix" type="fixed">
    <parent link="desk"/><child link="housing_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="housing_bottom">
    <inertial><origin xyz="0.26 -0.0125 0.425" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0117271" ixy="0" ixz="0" iyy="0.0114167" iyz="0" izz="0.0231271"/></inertial>
    <visual><origin xyz="0.26 -0.0125 0.425" rpy="0 0 0"/><geometry><box size="0.37 0.375 0.01"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.26 -0.0125 0.425" rpy="0 0 0"/><geometry><box size="0.37 0.375 0.01"/></geometry></collision>
  </link>
  <joint name="housing_bottom_fix" type="fixed">
    <parent link="desk"/><child link="housing_bottom"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="housing_back">
    <inertial><origin xyz="0.26 0.1675 0.5" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.00165208" ixy="0" ixz="0" iyy="0.0130417" iyz="0" izz="0.0114271"/></inertial>
    <visual><origin xyz="0.26 0.1675 0.5" rpy="0 0 0"/><geometry><box size="0.37 0.015 0.14"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0.26 0.1675 0.5" rpy="0 0 0"/><geometry><box size="0.37 0.015 0.14"/></geometry></collision>
  </link>
  <joint name="housing_back_fix" type="fixed">
    <parent link="desk"/><child link="housing_back"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="cabinet_back">
    <inertial><origin xyz="0 0.29 0.69" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.00273333" ixy="0" ixz="0" iyy="0.0860333" iyz="0" izz="0.0833667"/></inertial>
    <visual><origin xyz="0 0.29 0.69" rpy="0 0 0"/><geometry><box size="1 0.02 0.18"/></geometry><material name="cabinet"/></visual>
    <collision><origin xyz="0 0.29 0.69" rpy="0 0 0"/><geometry><box size="1 0.02 0.18"/></geometry></collision>
  </link>
  <joint name="cabinet_back_fix" type="fixed">
    <parent link="desk"/><child link="cabinet_back"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="cabinet_left">
    <inertial><origin xyz="-0.49 0.19 0.69" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0054" ixy="0" ixz="0" iyy="0.00273333" iyz="0" izz="0.00273333"/></inertial>
    <visual><origin xyz="-0.49 0.19 0.69" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.18"/></geometry><material name="cabinet"/></visual>
    <collision><origin xyz="-0.49 0.19 0.69" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.18"/></geometry></collision>
  </link>
  <joint name="cabinet_left_fix" type="fixed">
    <parent link="desk"/><child link="cabinet_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="cabinet_right">
    <inertial><origin xyz="0.49 0.19 0.69" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0054" ixy="0" ixz="0" iyy="0.00273333" iyz="0" izz="0.00273333"/></inertial>
    <visual><origin xyz="0.49 0.19 0.69" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.18"/></geometry><material name="cabinet"/></visual>
    <collision><origin xyz="0.49 0.19 0.69" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.18"/></geometry></collision>
  </link>
  <joint name="cabinet_right_fix" type="fixed">
    <parent link="desk"/><child link="cabinet_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="cabinet_divider">
    <inertial><origin xyz="0 0.19 0.69" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0054" ixy="0" ixz="0" iyy="0.00273333" iyz="0" izz="0.00273333"/></inertial>
    <visual><origin xyz="0 0.19 0.69" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.18"/></geometry><material name="cabinet"/></visual>
    <collision><origin xyz="0 0.19 0.69" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.18"/></geometry></collision>
  </link>
  <joint name="cabinet_divider_fix" type="fixed">
    <parent link="desk"/><child link="cabinet_divider"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="shelf_board">
    <inertial><origin xyz="0 0.2 0.79" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.00336667" ixy="0" ixz="0" iyy="0.0833667" iyz="0" izz="0.0866667"/></inertial>
    <visual><origin xyz="0 0.2 0.79" rpy="0 0 0"/><geometry><box size="1 0.2 0.02"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0.2 0.79" rpy="0 0 0"/><geometry><box size="1 0.2 0.02"/></geometry></collision>
  </link>
  <joint name="shelf_board_fix" type="fixed">
    <parent link="desk"/><child link="shelf_board"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="shelf_back">
    <inertial><origin xyz="0 0.29 0.86" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.00123333" ixy="0" ixz="0" iyy="0.0845333" iyz="0" izz="0.0833667"/></inertial>
    <visual><origin xyz="0 0.29 0.86" rpy="0 0 0"/><geometry><box size="1 0.02 0.12"/></geometry><material name="cabinet"/></visual>
    <collision><origin xyz="0 0.29 0.86" rpy="0 0 0"/><geometry><box size="1 0.02 0.12"/></geometry></collision>
  </link>
  <joint name="shelf_back_fix" type="fixed">
    <parent link="desk"/><child link="shelf_back"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="shelf_left">
    <inertial><origin xyz="-0.49 0.19 0.86" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0039" ixy="0" ixz="0" iyy="0.00123333" iyz="0" izz="0.00273333"/></inertial>
    <visual><origin xyz="-0.49 0.19 0.86" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.12"/></geometry><material name="cabinet"/></visual>
    <collision><origin xyz="-0.49 0.19 0.86" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.12"/></geometry></collision>
  </link>
  <joint name="shelf_left_fix" type="fixed">
    <parent link="desk"/><child link="shelf_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="shelf_right">
    <inertial><origin xyz="0.49 0.19 0.86" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.0039" ixy="0" ixz="0" iyy="0.00123333" iyz="0" izz="0.00273333"/></inertial>
    <visual><origin xyz="0.49 0.19 0.86" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.12"/></geometry><material name="cabinet"/></visual>
    <collision><origin xyz="0.49 0.19 0.86" rpy="0 0 0"/><geometry><box size="0.02 0.18 0.12"/></geometry></collision>
  </link>
  <joint name="shelf_right_fix" type="fixed">
    <parent link="desk"/><child link="shelf_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="door">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="2"/><inertia ixx="0.00485417" ixy="0" ixz="0" iyy="0.0400833" iyz="0" izz="0.0353042"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.46 0.015 0.17"/></geometry><material name="door"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.46 0.015 0.17"/></geometry></collision>
  </link>
  <joint name="door_joint" type="prismatic">
    <parent link="desk"/><child link="door"/>
    <origin xyz="-0.245 0.0825 0.69" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.49" effort="50" velocity="1"/>
  </joint>
  <link name="door_knob">
    <inertial><origin xyz="0 -0.0225 0.035" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.000148333" ixy="0" ixz="0" iyy="0.000144167" iyz="0" izz="1.08333e-05"/></inertial>
    <visual><origin xyz="0 -0.0225 0.035" rpy="0 0 0"/><geometry><box size="0.02 0.03 0.13"/></geometry><material name="metal"/></visual>
    <collision><origin xyz="0 -0.0225 0.035" rpy="0 0 0"/><geometry><box size="0.02 0.03 0.13"/></geometry></collision>
  </link>
  <joint name="door_knob_fix" type="fixed">
    <parent link="door"/><child link="door_knob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="drawer">
    <inertial><origin xyz="0 0 0.005" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.0144625" ixy="0" ixz="0" iyy="0.013625" iyz="0" izz="0.0280625"/></inertial>
    <visual><origin xyz="0 0 0.005" rpy="0 0 0"/><geometry><box size="0.33 0.34 0.01"/></geometry><material name="drawer"/></visual>
    <collision><origin xyz="0 0 0.005" rpy="0 0 0"/><geometry><box size="0.33 0.34 0.01"/></geometry></collision>
  </link>
  <joint name="drawer_joint" type="prismatic">
    <parent link="desk"/><child link="drawer"/>
    <origin xyz="0.26 -0.02 0.435" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.18" effort="50" velocity="1"/>
  </joint>
  <link name="drawer_left">
    <inertial><origin xyz="-0.16 0 0.0675" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="0.00214708" ixy="0" ixz="0" iyy="0.000222083" iyz="0" izz="0.00192833"/></inertial>
    <visual><origin xyz="-0.16 0 0.0675" rpy="0 0 0"/><geometry><box size="0.01 0.34 0.115"/></geometry><material name="drawer"/></visual>
    <collision><origin xyz="-0.16 0 0.0675" rpy="0 0 0"/><geometry><box size="0.01 0.34 0.115"/></geometry></collision>
  </link>
  <joint name="drawer_left_fix" type="fixed">
    <parent link="drawer"/><child link="drawer_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="drawer_right">
    <inertial><origin xyz="0.16 0 0.0675" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="0.00214708" ixy="0" ixz="0" iyy="0.000222083" iyz="0" izz="0.00192833"/></inertial>
    <visual><origin xyz="0.16 0 0.0675" rpy="0 0 0"/><geometry><box size="0.01 0.34 0.115"/></geometry><material name="drawer"/></visual>
    <collision><origin xyz="0.16 0 0.0675" rpy="0 0 0"/><geometry><box size="0.01 0.34 0.115"/></geometry></collision>
  </link>
  <joint name="drawer_right_fix" type="fixed">
    <parent link="drawer"/><child link="drawer_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="drawer_back">
    <inertial><origin xyz="0 0.165 0.0675" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="0.000222083" ixy="0" ixz="0" iyy="0.00182208" iyz="0" izz="0.00160333"/></inertial>
    <visual><origin xyz="0 0.165 0.0675" rpy="0 0 0"/><geometry><box size="0.31 0.01 0.115"/></geometry><material name="drawer"/></visual>
    <collision><origin xyz="0 0.165 0.0675" rpy="0 0 0"/><geometry><box size="0.31 0.01 0.115"/></geometry></collision>
  </link>
  <joint name="drawer_back_fix" type="fixed">
    <parent link="drawer"/><child link="drawer_back"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="drawer_front">
    <inertial><origin xyz="0 -0.1775 0.0625" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="0.000264167" ixy="0" ixz="0" iyy="0.00207542" iyz="0" izz="0.00181875"/></inertial>
    <visual><origin xyz="0 -0.1775 0.0625" rpy="0 0 0"/><geometry><box size="0.33 0.015 0.125"/></geometry><material name="drawer"/></visual>
    <collision><origin xyz="0 -0.1775 0.0625" rpy="0 0 0"/><geometry><box size="0.33 0.015 0.125"/></geometry></collision>
  </link>
  <joint name="drawer_front_fix" type="fixed">
    <parent link="drawer"/><child link="drawer_front"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="drawer_handle">
    <inertial><origin xyz="0 -0.245 0.065" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="1.33333e-05" ixy="0" ixz="0" iyy="0.000246667" iyz="0" izz="0.000246667"/></inertial>
    <visual><origin xyz="0 -0.245 0.065" rpy="0 0 0"/><geometry><box size="0.12 0.02 0.02"/></geometry><material name="metal"/></visual>
    <collision><origin xyz="0 -0.245 0.065" rpy="0 0 0"/><geometry><box size="0.12 0.02 0.02"/></geometry></collision>
  </link>
  <joint name="drawer_handle_fix" type="fixed">
    <parent link="drawer"/><child link="drawer_handle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="drawer_post_left">
    <inertial><origin xyz="-0.0525 -0.21 0.065" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="4.83333e-05" ixy="0" ixz="0" iyy="1.04167e-05" iyz="0" izz="4.54167e-05"/></inertial>
    <visual><origin xyz="-0.0525 -0.21 0.065" rpy="0 0 0"/><geometry><box size="0.015 0.05 0.02"/></geometry><material name="metal"/></visual>
    <collision><origin xyz="-0.0525 -0.21 0.065" rpy="0 0 0"/><geometry><box size="0.015 0.05 0.02"/></geometry></collision>
  </link>
  <joint name="drawer_post_left_fix" type="fixed">
    <parent link="drawer"/><child link="drawer_post_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="drawer_post_right">
    <inertial><origin xyz="0.0525 -0.21 0.065" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="4.83333e-05" ixy="0" ixz="0" iyy="1.04167e-05" iyz="0" izz="4.54167e-05"/></inertial>
    <visual><origin xyz="0.0525 -0.21 0.065" rpy="0 0 0"/><geometry><box size="0.015 0.05 0.02"/></geometry><material name="metal"/></visual>
    <collision><origin xyz="0.0525 -0.21 0.065" rpy="0 0 0"/><geometry><box size="0.015 0.05 0.02"/></geometry></collision>
  </link>
  <joint name="drawer_post_right_fix" type="fixed">
    <parent link="drawer"/><child link="drawer_post_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="button_red_housing">
    <inertial><origin xyz="0.18 0.2 0.804" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="3.05333e-05" ixy="0" ixz="0" iyy="3.05333e-05" iyz="0" izz="6e-05"/></inertial>
    <visual><origin xyz="0.18 0.2 0.804" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.008"/></geometry><material name="housing"/></visual>
  </link>
  <joint name="button_red_housing_fix" type="fixed">
    <parent link="desk"/><child link="button_red_housing"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="button_red">
    <inertial><origin xyz="0 0 0.01" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="2.02083e-05" ixy="0" ixz="0" iyy="2.02083e-05" iyz="0" izz="3.375e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/button_cap.obj"/></geometry><material name="button_red"/></visual>
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><box size="0.045 0.045 0.02"/></geometry></collision>
  </link>
  <joint name="button_red_joint" type="prismatic">
    <parent link="desk"/><child link="button_red"/>
    <origin xyz="0.18 0.2 0.813" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.012" effort="20" velocity="0.5"/>
  </joint>
  <link name="lamp_red">
    <inertial><origin xyz="0.18 0.275 0.875" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="7.08333e-06" ixy="0" ixz="0" iyy="1.33333e-05" iyz="0" izz="7.08333e-06"/></inertial>
    <visual><origin xyz="0.18 0.275 0.875" rpy="0 0 0"/><geometry><box size="0.04 0.01 0.04"/></geometry><material name="lamp_red"/></visual>
  </link>
  <joint name="lamp_red_fix" type="fixed">
    <parent link="desk"/><child link="lamp_red"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="button_green_housing">
    <inertial><origin xyz="0.28 0.2 0.804" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="3.05333e-05" ixy="0" ixz="0" iyy="3.05333e-05" iyz="0" izz="6e-05"/></inertial>
    <visual><origin xyz="0.28 0.2 0.804" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.008"/></geometry><material name="housing"/></visual>
  </link>
  <joint name="button_green_housing_fix" type="fixed">
    <parent link="desk"/><child link="button_green_housing"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="button_green">
    <inertial><origin xyz="0 0 0.01" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="2.02083e-05" ixy="0" ixz="0" iyy="2.02083e-05" iyz="0" izz="3.375e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/button_cap.obj"/></geometry><material name="button_green"/></visual>
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><box size="0.045 0.045 0.02"/></geometry></collision>
  </link>
  <joint name="button_green_joint" type="prismatic">
    <parent link="desk"/><child link="button_green"/>
    <origin xyz="0.28 0.2 0.813" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.012" effort="20" velocity="0.5"/>
  </joint>
  <link name="lamp_green">
    <inertial><origin xyz="0.28 0.275 0.875" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="7.08333e-06" ixy="0" ixz="0" iyy="1.33333e-05" iyz="0" izz="7.08333e-06"/></inertial>
    <visual><origin xyz="0.28 0.275 0.875" rpy="0 0 0"/><geometry><box size="0.04 0.01 0.04"/></geometry><material name="lamp_green"/></visual>
  </link>
  <joint name="lamp_green_fix" type="fixed">
    <parent link="desk"/><child link="lamp_green"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="button_blue_housing">
    <inertial><origin xyz="0.38 0.2 0.804" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="3.05333e-05" ixy="0" ixz="0" iyy="3.05333e-05" iyz="0" izz="6e-05"/></inertial>
    <visual><origin xyz="0.38 0.2 0.804" rpy="0 0 0"/><geometry><box size="0.06 0.06 0.008"/></geometry><material name="housing"/></visual>
  </link>
  <joint name="button_blue_housing_fix" type="fixed">
    <parent link="desk"/><child link="button_blue_housing"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="button_blue">
    <inertial><origin xyz="0 0 0.01" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="2.02083e-05" ixy="0" ixz="0" iyy="2.02083e-05" iyz="0" izz="3.375e-05"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/button_cap.obj"/></geometry><material name="button_blue"/></visual>
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><box size="0.045 0.045 0.02"/></geometry></collision>
  </link>
  <joint name="button_blue_joint" type="prismatic">
    <parent link="desk"/><child link="button_blue"/>
    <origin xyz="0.38 0.2 0.813" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.012" effort="20" velocity="0.5"/>
  </joint>
  <link name="lamp_blue">
    <inertial><origin xyz="0.38 0.275 0.875" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="7.08333e-06" ixy="0" ixz="0" iyy="1.33333e-05" iyz="0" izz="7.08333e-06"/></inertial>
    <visual><origin xyz="0.38 0.275 0.875" rpy="0 0 0"/><geometry><box size="0.04 0.01 0.04"/></geometry><material name="lamp_blue"/></visual>
  </link>
  <joint name="lamp_blue_fix" type="fixed">
    <parent link="desk"/><child link="lamp_blue"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
