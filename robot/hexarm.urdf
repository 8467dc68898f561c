<?xml version="1.0"?>
<!--
  hexarm: a hexacopter carrying a 3-joint arm (revolute shoulder, revolute elbow, prismatic
  extension) and a two-finger gripper; uam's own second robot (issues 29 and 30), for the
  generic multibody model and rotor set (`uam robot`, `uam model`, `uam fk`, `uam.Multibody`).
  The paper's robot is aerial_manipulator.urdf; the controllers and engines fly only that one.
  Rotor data URDF cannot hold lives beside it in hexarm.toml (rotors on +z, rank 4) and
  hexarm_tilted.toml (the same rotors tilted alternately by 20 deg, rank 6).
  Units: SI (m, kg, kg m^2, rad, N, N m).

  Frames (docs/robot.md, "hexarm"):
  - base_link: the hexacopter's body frame at its centre of mass; x towards rotor 1, z up.
    Six coplanar rotors 0.185 m from the z axis every 60 deg, 0.03 m above the centre of mass.
  - arm_mount (fixed) 0.04 m below the base; shoulder (revolute, axis y) 0.04 m below the
    mount. At every joint zero the arm hangs straight down (-z of the base).
  - elbow (revolute, axis y) 0.16 m down the upper arm; extension (prismatic along the
    forearm's -z, 0 to 0.10 m) 0.08 m down the forearm, the slider riding inside it.
  - tool (fixed) -> tool_frame: 0.10 m down the slider, rotated Ry(pi/2) so that its x axis is
    the approach direction (down the arm) and the fingers close along its y, as on the paper
    robot's end_effector.
  - finger_left_joint, finger_right_joint (prismatic, the right one mimicking the left): at
    +-0.025 m along the slider's y beside the tool point; positive values open.

  Sources (each value's origin beside it):
  - base_link mass 2.647 kg and its principal inertias: IRI's Borinot hexarotor
    (borinot__base_link of `borinot_flying_arm_2.urdf`, PyPI's example-robot-data 4.x), its
    centre of mass taken as the base origin (Borinot's lies 2.4 mm / 20.2 mm off it).
  - upper arm 0.14853845 kg and forearm 0.115 kg, their lengths 0.160 m and 0.130 m, the
    shoulder's and elbow's effort 2.5 N m and range +-1.6707963 rad: Borinot's flying_arm_2
    (flying_arm_2__link1, __link2 and their joints, same file).
  - the rotor layout and constants: hexarm.toml (crocoddyl's aerial_manipulator_fwddyn.py).
  - ASSUMED (no published part): the mount (50 g), the slider with its linear actuator, the
    gripper servo and palm (80 g; a micro linear actuator of the Actuonix L16 class, 0.10 m
    stroke, 20 N, 0.03 m/s), the joint speeds (4.8 rad/s, a Dynamixel XM430-class no-load
    speed), and the fingers (10 g each, 10 N, as the paper robot's).
  Link inertias other than the base's are uniform solid boxes of the part's size
  (I = m / 12 (b^2 + c^2)), the box given by each link's collision geometry.
  Collision geometry is primitive only (boxes and cylinders).
-->
<robot name="hexarm">
  <material name="body_grey"><color rgba="0.25 0.27 0.30 1.0"/></material>
  <material name="rotor_red"><color rgba="0.85 0.20 0.18 0.85"/></material>
  <material name="rotor_black"><color rgba="0.12 0.12 0.12 0.85"/></material>
  <material name="arm_orange"><color rgba="0.95 0.55 0.10 1.0"/></material>
  <material name="servo_blue"><color rgba="0.15 0.35 0.75 1.0"/></material>
  <material name="finger_green"><color rgba="0.20 0.70 0.35 1.0"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <!-- Borinot's base_link (example-robot-data). -->
      <mass value="2.647"/>
      <inertia ixx="0.027246422051605018" ixy="0" ixz="0" iyy="0.026854677520396303" iyz="0"
        izz="0.039807168462897885"/>
    </inertial>
    <visual name="hull">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.16 0.06"/></geometry>
      <material name="body_grey"/>
    </visual>
    <!-- Three arms through the centre, each carrying two opposite rotors (0, 60, 120 deg). -->
    <visual name="arm_14">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.37 0.02 0.012"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual name="arm_25">
      <origin xyz="0 0 0.02" rpy="0 0 1.0471975511965976"/>
      <geometry><box size="0.37 0.02 0.012"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual name="arm_36">
      <origin xyz="0 0 0.02" rpy="0 0 2.0943951023931953"/>
      <geometry><box size="0.37 0.02 0.012"/></geometry>
      <material name="body_grey"/>
    </visual>
    <!-- 7-inch propeller discs (radius 0.0889 m) at the hubs of hexarm.toml. -->
    <visual name="rotor_1">
      <origin xyz="0.185 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.006"/></geometry>
      <material name="rotor_red"/>
    </visual>
    <visual name="rotor_2">
      <origin xyz="0.0925 0.1602147 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.006"/></geometry>
      <material name="rotor_black"/>
    </visual>
    <visual name="rotor_3">
      <origin xyz="-0.0925 0.1602147 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.006"/></geometry>
      <material name="rotor_black"/>
    </visual>
    <visual name="rotor_4">
      <origin xyz="-0.185 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.006"/></geometry>
      <material name="rotor_black"/>
    </visual>
    <visual name="rotor_5">
      <origin xyz="-0.0925 -0.1602147 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.006"/></geometry>
      <material name="rotor_black"/>
    </visual>
    <visual name="rotor_6">
      <origin xyz="0.0925 -0.1602147 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.006"/></geometry>
      <material name="rotor_black"/>
    </visual>
    <collision name="hull">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.16 0.06"/></geometry>
    </collision>
    <collision name="rotor_1">
      <origin xyz="0.185 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.01"/></geometry>
    </collision>
    <collision name="rotor_2">
      <origin xyz="0.0925 0.1602147 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.01"/></geometry>
    </collision>
    <collision name="rotor_3">
      <origin xyz="-0.0925 0.1602147 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.01"/></geometry>
    </collision>
    <collision name="rotor_4">
      <origin xyz="-0.185 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.01"/></geometry>
    </collision>
    <collision name="rotor_5">
      <origin xyz="-0.0925 -0.1602147 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.01"/></geometry>
    </collision>
    <collision name="rotor_6">
      <origin xyz="0.0925 -0.1602147 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0889" length="0.01"/></geometry>
    </collision>
  </link>

  <!-- The bracket under the hull that carries the shoulder servo: 50 g (ASSUMED), a 40 mm
       box. -->
  <link name="arm_mount">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.3333333333333333e-05" ixy="0" ixz="0" iyy="1.3333333333333333e-05"
        iyz="0" izz="1.3333333333333333e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
    </collision>
  </link>
  <joint name="mount" type="fixed">
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="arm_mount"/>
  </joint>

  <!-- Upper arm: Borinot's flying_arm_2__link1 (148.5 g, 0.160 m), a 30 x 30 x 160 mm box. -->
  <link name="upper_arm">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00032802241041666666" ixy="0" ixz="0" iyy="0.00032802241041666666"
        iyz="0" izz="2.22807675e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.16"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.16"/></geometry>
    </collision>
  </link>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <parent link="arm_mount"/>
    <child link="upper_arm"/>
    <axis xyz="0 1 0"/>
    <!-- Borinot's range and effort; speed ASSUMED (XM430-class, 46 rpm). -->
    <limit lower="-1.6707963267948966" upper="1.6707963267948966" effort="2.5" velocity="4.8"/>
  </joint>

  <!-- Forearm: Borinot's flying_arm_2__link2 (115 g, 0.130 m), a 30 x 30 x 130 mm box; the
       slider's guide. -->
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.115"/>
      <inertia ixx="0.00017058333333333338" ixy="0" ixz="0" iyy="0.00017058333333333338"
        iyz="0" izz="1.725e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.13"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.13"/></geometry>
    </collision>
  </link>
  <joint name="elbow" type="revolute">
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6707963267948966" upper="1.6707963267948966" effort="2.5" velocity="4.8"/>
  </joint>

  <!-- Slider: the linear actuator's rod with the gripper servo and palm, 80 g (ASSUMED), a
       20 x 20 x 100 mm box. -->
  <link name="slider">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="6.933333333333334e-05" ixy="0" ixz="0" iyy="6.933333333333334e-05"
        iyz="0" izz="5.333333333333334e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.10"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual name="palm">
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.08 0.01"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.10"/></geometry>
    </collision>
  </link>
  <joint name="extension" type="prismatic">
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <parent link="forearm"/>
    <child link="slider"/>
    <axis xyz="0 0 -1"/>
    <!-- 0.10 m stroke, 20 N, 0.03 m/s (ASSUMED, L16-class micro linear actuator). -->
    <limit lower="0" upper="0.10" effort="20.0" velocity="0.03"/>
  </joint>

  <!-- Two fingers on one pinion, as the paper robot's (10 g each, a 20 x 10 x 50 mm box):
       positive joint values open the gripper. -->
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.010"/>
      <inertia ixx="2.166666666666667e-06" ixy="0" ixz="0" iyy="2.4166666666666675e-06"
        iyz="0" izz="4.166666666666667e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
      <material name="finger_green"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <origin xyz="0 0.025 -0.10" rpy="0 0 0"/>
    <parent link="slider"/>
    <child link="finger_left"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.012" upper="0.020" effort="10.0" velocity="0.1"/>
  </joint>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.010"/>
      <inertia ixx="2.166666666666667e-06" ixy="0" ixz="0" iyy="2.4166666666666675e-06"
        iyz="0" izz="4.166666666666667e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
      <material name="finger_green"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <origin xyz="0 -0.025 -0.10" rpy="0 0 0"/>
    <parent link="slider"/>
    <child link="finger_right"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.012" upper="0.020" effort="10.0" velocity="0.1"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0"/>
  </joint>

  <!-- The tool frame between the fingertips: x down the arm (approach), y the fingers'. -->
  <link name="tool_frame"/>
  <joint name="tool" type="fixed">
    <origin xyz="0 0 -0.10" rpy="0 1.5707963267948966 0"/>
    <parent link="slider"/>
    <child link="tool_frame"/>
  </joint>
</robot>
