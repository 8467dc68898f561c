<?xml version="1.0"?>
<!--
  uam aerial manipulator: an AscTec-Pelican-class quadrotor carrying a 2-DOF arm and a
  two-finger parallel gripper (Khalifa, Shaaban and Khalifa 2025, Table 2).

  This file is the single source of every model in uam (analytic model, Rapier engine, renderer,
  Rerun recording). Rotor data URDF cannot hold lives beside it in aerial_manipulator.toml.
  Units: SI (m, kg, kg m^2, rad, N, N m).

  Frames (see docs/robot.md):
  - base_link: the quadrotor's body frame Sigma_b at its centre of mass; x_b towards rotor 1.
  - joint_1 at (0, 0, -L0), axis parallel to x_b. At theta1 = theta2 = 0 the arm points along
    -y_b; theta1 = pi/2 hangs it straight down ("fully extended home position").
  - joint_2 at L1 along link_1's -y, axis z of link_1 (parallel to y_b when the arm hangs down).
  - end_effector: L2 along link_2's -y, rotated Rz(-pi/2) so that the chain is paper Eq. 6:
    R_e^b = Rx(theta1) Rz(theta2 - pi/2). Its x axis is the approach direction; the fingers
    close along its y axis.
  Table 2: m = 1 kg, Ix/Iy/Iz, L0 = 30 mm, L1 = 70 mm, L2 = 85 mm, m0 = 30 g, m1 = 55 g,
  m2 = 112 g (link 2 with the gripper: 92 g + two 10 g fingers). Link centres of mass and
  inertias are not in the paper: they are uniform-box estimates of the parts drawn in Fig. 1
  (docs/robot.md gives the derivation).
  Finger joint zero: inner faces 20 mm from the tool point, i.e. closed on the 40 mm payload
  cube; the 8-DoF model treats the gripper as rigid in that state.
-->
<robot name="uam_aerial_manipulator">
  <material name="body_grey"><color rgba="0.25 0.27 0.30 1.0"/></material>
  <material name="rotor_red"><color rgba="0.85 0.20 0.18 0.85"/></material>
  <material name="rotor_black"><color rgba="0.12 0.12 0.12 0.85"/></material>
  <material name="arm_orange"><color rgba="0.95 0.55 0.10 1.0"/></material>
  <material name="servo_blue"><color rgba="0.15 0.35 0.75 1.0"/></material>
  <material name="finger_green"><color rgba="0.20 0.70 0.35 1.0"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="13.215e-3" ixy="0" ixz="0" iyy="12.522e-3" iyz="0" izz="23.527e-3"/>
    </inertial>
    <visual name="hull">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.14 0.05"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual name="arm_x">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.447 0.02 0.012"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual name="arm_y">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.02 0.447 0.012"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual name="rotor_1">
      <origin xyz="0.2235 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.006"/></geometry>
      <material name="rotor_red"/>
    </visual>
    <visual name="rotor_2">
      <origin xyz="0 -0.2235 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.006"/></geometry>
      <material name="rotor_black"/>
    </visual>
    <visual name="rotor_3">
      <origin xyz="-0.2235 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.006"/></geometry>
      <material name="rotor_black"/>
    </visual>
    <visual name="rotor_4">
      <origin xyz="0 0.2235 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.006"/></geometry>
      <material name="rotor_black"/>
    </visual>
    <collision name="hull">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.14 0.05"/></geometry>
    </collision>
    <collision name="rotor_1">
      <origin xyz="0.2235 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
    </collision>
    <collision name="rotor_2">
      <origin xyz="0 -0.2235 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
    </collision>
    <collision name="rotor_3">
      <origin xyz="-0.2235 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
    </collision>
    <collision name="rotor_4">
      <origin xyz="0 0.2235 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
    </collision>
  </link>

  <!-- L0: the mount that carries joint 1's servo below the hull (m0 = 30 g). -->
  <link name="link_0">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.030"/>
      <inertia ixx="4.5e-6" ixy="0" ixz="0" iyy="6.25e-6" iyz="0" izz="6.25e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.03"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.04 0.03 0.03"/></geometry>
    </collision>
  </link>
  <joint name="arm_mount" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_0"/>
  </joint>

  <!-- L1 = 70 mm, m1 = 55 g, carrying joint 2's servo at its far end. -->
  <link name="link_1">
    <inertial>
      <origin xyz="0 -0.042 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="2.53e-5" ixy="0" ixz="0" iyy="6.99e-6" iyz="0" izz="2.66e-5"/>
    </inertial>
    <visual name="tube">
      <origin xyz="0 -0.035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.008" length="0.07"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <visual name="servo_2">
      <origin xyz="0 -0.07 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.04"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <collision>
      <origin xyz="0 -0.035 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.008" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 -0.030" rpy="0 0 0"/>
    <parent link="link_0"/>
    <child link="link_1"/>
    <axis xyz="1 0 0"/>
    <!-- HS-5485HB: 0.70 N m, about 6 rad/s. -->
    <limit lower="-0.2" upper="3.3416" effort="0.7" velocity="6.0"/>
  </joint>

  <!-- L2 = 85 mm to the tool point; link 2 with the gripper servo and palm is 92 g. -->
  <link name="link_2">
    <inertial>
      <origin xyz="0 -0.045 0" rpy="0 0 0"/>
      <mass value="0.092"/>
      <inertia ixx="3.45e-5" ixy="0" ixz="0" iyy="2.61e-5" iyz="0" izz="4.68e-5"/>
    </inertial>
    <visual name="tube">
      <origin xyz="0 -0.025 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.006" length="0.05"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <visual name="palm">
      <origin xyz="0 -0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.01 0.03"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <collision name="tube">
      <origin xyz="0 -0.025 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.006" length="0.05"/></geometry>
    </collision>
    <collision name="palm">
      <origin xyz="0 -0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.01 0.03"/></geometry>
    </collision>
  </link>
  <joint name="joint_2" type="revolute">
    <origin xyz="0 -0.070 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 0 1"/>
    <!-- HS-422: 0.40 N m, about 5.5 rad/s. -->
    <limit lower="-2.0" upper="2.0" effort="0.4" velocity="5.5"/>
  </joint>

  <!-- Two parallel fingers on one HS-422 pinion (radius in aerial_manipulator.toml):
       positive joint values open the gripper. -->
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.010"/>
      <inertia ixx="2.42e-6" ixy="0" ixz="0" iyy="4.2e-7" iyz="0" izz="2.17e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.02"/></geometry>
      <material name="finger_green"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.02"/></geometry>
    </collision>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <origin xyz="0.025 -0.085 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="finger_left"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.012" upper="0.020" effort="10.0" velocity="0.1"/>
  </joint>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.010"/>
      <inertia ixx="2.42e-6" ixy="0" ixz="0" iyy="4.2e-7" iyz="0" izz="2.17e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.02"/></geometry>
      <material name="finger_green"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.02"/></geometry>
    </collision>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <origin xyz="-0.025 -0.085 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="finger_right"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.012" upper="0.020" effort="10.0" velocity="0.1"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0"/>
  </joint>

  <!-- The tool frame Sigma_e of Eq. 2-3 and 6, between the fingertips. -->
  <link name="end_effector"/>
  <joint name="tool_frame" type="fixed">
    <origin xyz="0 -0.085 0" rpy="0 0 -1.5707963267948966"/>
    <parent link="link_2"/>
    <child link="end_effector"/>
  </joint>
</robot>
