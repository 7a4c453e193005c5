<?xml version="1.0" ?>
<!--
  Hexa parallel robot (6 x R-U-S) as a TREE URDF; the six loop closures live beside it.

  Standalone use (any xacro front end), e.g. the paper's design 60:
    xacro hexa.urdf.xacro r_B:=0.1912 r_P:=0.1498 theta_P:=119.9891 l1:=0.25 l2:=0.4162 \
          layout:=radial > hexa.urdf
  hexa-pin renders it from Python (hexa_pin.model.urdf) and writes the closures YAML
  (hexa_pin.model.closures) next to the URDF: six 3D point closures rod_tip_i == platform_anchor_i.

  Arguments (lengths [m], theta_P [deg], density [kg/m^3], cross_mass [kg]):
    r_B r_P theta_P l1 l2   the paper's design vector gamma
    layout                  radial | tangential (arm direction e_i at theta_i = 0)
    link_radius plate_thickness density   physical data (solid cylinders, solid disc)
    cross_mass              mass of each universal-joint cross link (default 0: massless)
    mount                   ceiling | floor: how the base is placed in `world` (below)
    part                    all (default) | legs | platform: legs is the tree without the
                            platform, platform the platform alone with its anchor frames, for
                            loaders that cannot hold a floating joint (pybullet fixes it)
  Values hexa_pin.design.Design refuses are refused here too (xacro.fatal), with its ranges;
  so is an argument this file does not declare (a typo such as gamma:= would be ignored).

  Conventions: base frame at the base centre, z toward the platform, x on the bisector of the
  first hinge pair. Leg i (1..6) frame at B_i has axes (e_i, z, h_i), h_i = e_i x z, so the
  motor joint turns about local z and the arm lies along local x from B_i to U_i.
  Universal joint at U_i: ujoint_i_a about h_i (local z, fixed in the arm), then ujoint_i_b
  about the cross link's local y, which is normal to h_i and, at every configuration, to the
  rod (rod = local x of rod_i). At zero U-joint angles the rod continues the arm; angles
  (a, b) give the rod direction Rz(a) Ry(b) x in arm axes, so b = +-90 deg (rod parallel to
  h_i) is the joint's own singularity. The platform (disc centred on its frame, spherical
  joints in its z = 0 plane) hangs on a floating joint from the base.

  Mounting (REP 103: `world` z up, so every loader's default gravity -9.81 along world z is
  right): the root link `world` holds `base` by the fixed joint `world_joint`, turned by pi
  about x for mount:=ceiling (base z, toward the platform, points down: gravity is +9.81
  along base z, hexa-pin's default) and not at all for mount:=floor (-9.81 along base z).
  The base centre is the world origin either way, so no base-frame number depends on it.
  Frame links carry an explicit zero inertial: loaders that give a link without one a
  default mass (pybullet: 1 kg) see none.
-->
<robot name="hexa">
  <material name="arm">
    <color rgba="0.25 0.45 0.8 1"/>
  </material>
  <material name="rod">
    <color rgba="0.8 0.8 0.8 1"/>
  </material>
  <material name="plate">
    <color rgba="0.9 0.55 0.2 1"/>
  </material>
  <link name="world"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin rpy="3.141592653589793 0 0" xyz="0 0 0"/>
  </joint>
  <link name="base">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
  </joint>
  <link name="platform">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="1.9034315498770498"/>
      <inertia ixx="0.010694131958708058" ixy="0" ixz="0" iyy="0.010694131958708058" iyz="0" izz="0.021356540058251494"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.01" radius="0.1498"/>
      </geometry>
      <material name="plate"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.01" radius="0.1498"/>
      </geometry>
    </collision>
  </link>
  <link name="platform_anchor_1">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="platform_anchor_1_joint" type="fixed">
    <parent link="platform"/>
    <child link="platform_anchor_1"/>
    <origin rpy="0 0 0" xyz="0.07491233969396219 -0.12972348037875184 0"/>
  </joint>
  <link name="platform_anchor_2">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="platform_anchor_2_joint" type="fixed">
    <parent link="platform"/>
    <child link="platform_anchor_2"/>
    <origin rpy="0 0 0" xyz="0.07491233969396219 0.12972348037875184 0"/>
  </joint>
  <link name="platform_anchor_3">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="platform_anchor_3_joint" type="fixed">
    <parent link="platform"/>
    <child link="platform_anchor_3"/>
    <origin rpy="0 0 0" xyz="0.07488765962835019 0.12973772942127654 0"/>
  </joint>
  <link name="platform_anchor_4">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="platform_anchor_4_joint" type="fixed">
    <parent link="platform"/>
    <child link="platform_anchor_4"/>
    <origin rpy="0 0 0" xyz="-0.14979999932231236 1.4249042524798914e-05 0"/>
  </joint>
  <link name="platform_anchor_5">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="platform_anchor_5_joint" type="fixed">
    <parent link="platform"/>
    <child link="platform_anchor_5"/>
    <origin rpy="0 0 0" xyz="-0.14979999932231236 -1.4249042524798914e-05 0"/>
  </joint>
  <link name="platform_anchor_6">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="platform_anchor_6_joint" type="fixed">
    <parent link="platform"/>
    <child link="platform_anchor_6"/>
    <origin rpy="0 0 0" xyz="0.07488765962835019 -0.12973772942127654 0"/>
  </joint>
  <joint name="motor_1" type="revolute">
    <parent link="base"/>
    <child link="arm_1"/>
    <origin rpy="1.5707963267948966 0 -0.745678056455744" xyz="0.14046087938790497 -0.12972348037875184 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-3.141592653589793" upper="3.141592653589793" velocity="20"/>
  </joint>
  <link name="arm_1">
    <inertial>
      <origin rpy="0 0 0" xyz="0.125 0 0"/>
      <mass value="0.21205750411731106"/>
      <inertia ixx="1.0602875205865554e-05" ixy="0" ixz="0" iyy="0.0011097676048805944" iyz="0" izz="0.0011097676048805944"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
      <material name="arm"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="ujoint_1_a" type="revolute">
    <parent link="arm_1"/>
    <child link="cross_1"/>
    <origin rpy="0 0 0" xyz="0.25 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="cross_1">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0" ixz="0" iyy="0.0" iyz="0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="ujoint_1_b" type="revolute">
    <parent link="cross_1"/>
    <child link="rod_1"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="rod_1">
    <inertial>
      <origin rpy="0 0 0" xyz="0.2081 0 0"/>
      <mass value="0.35303333285449945"/>
      <inertia ixx="1.7651666642724974e-05" ixy="0" ixz="0" iyy="0.005104933776520409" iyz="0" izz="0.005104933776520409"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <link name="rod_tip_1">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="rod_tip_1_joint" type="fixed">
    <parent link="rod_1"/>
    <child link="rod_tip_1"/>
    <origin rpy="0 0 0" xyz="0.4162 0 0"/>
  </joint>
  <joint name="motor_2" type="revolute">
    <parent link="base"/>
    <child link="arm_2"/>
    <origin rpy="1.5707963267948966 0 0.745678056455744" xyz="0.14046087938790497 0.12972348037875184 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-3.141592653589793" upper="3.141592653589793" velocity="20"/>
  </joint>
  <link name="arm_2">
    <inertial>
      <origin rpy="0 0 0" xyz="0.125 0 0"/>
      <mass value="0.21205750411731106"/>
      <inertia ixx="1.0602875205865554e-05" ixy="0" ixz="0" iyy="0.0011097676048805944" iyz="0" izz="0.0011097676048805944"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
      <material name="arm"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="ujoint_2_a" type="revolute">
    <parent link="arm_2"/>
    <child link="cross_2"/>
    <origin rpy="0 0 0" xyz="0.25 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="cross_2">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0" ixz="0" iyy="0.0" iyz="0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="ujoint_2_b" type="revolute">
    <parent link="cross_2"/>
    <child link="rod_2"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="rod_2">
    <inertial>
      <origin rpy="0 0 0" xyz="0.2081 0 0"/>
      <mass value="0.35303333285449945"/>
      <inertia ixx="1.7651666642724974e-05" ixy="0" ixz="0" iyy="0.005104933776520409" iyz="0" izz="0.005104933776520409"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <link name="rod_tip_2">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="rod_tip_2_joint" type="fixed">
    <parent link="rod_2"/>
    <child link="rod_tip_2"/>
    <origin rpy="0 0 0" xyz="0.4162 0 0"/>
  </joint>
  <joint name="motor_3" type="revolute">
    <parent link="base"/>
    <child link="arm_3"/>
    <origin rpy="1.5707963267948966 0 1.3487170459374513" xyz="0.042113389781378796 0.18650442997720365 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-3.141592653589793" upper="3.141592653589793" velocity="20"/>
  </joint>
  <link name="arm_3">
    <inertial>
      <origin rpy="0 0 0" xyz="0.125 0 0"/>
      <mass value="0.21205750411731106"/>
      <inertia ixx="1.0602875205865554e-05" ixy="0" ixz="0" iyy="0.0011097676048805944" iyz="0" izz="0.0011097676048805944"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
      <material name="arm"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="ujoint_3_a" type="revolute">
    <parent link="arm_3"/>
    <child link="cross_3"/>
    <origin rpy="0 0 0" xyz="0.25 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="cross_3">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0" ixz="0" iyy="0.0" iyz="0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="ujoint_3_b" type="revolute">
    <parent link="cross_3"/>
    <child link="rod_3"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="rod_3">
    <inertial>
      <origin rpy="0 0 0" xyz="0.2081 0 0"/>
      <mass value="0.35303333285449945"/>
      <inertia ixx="1.7651666642724974e-05" ixy="0" ixz="0" iyy="0.005104933776520409" iyz="0" izz="0.005104933776520409"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <link name="rod_tip_3">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="rod_tip_3_joint" type="fixed">
    <parent link="rod_3"/>
    <child link="rod_tip_3"/>
    <origin rpy="0 0 0" xyz="0.4162 0 0"/>
  </joint>
  <joint name="motor_4" type="revolute">
    <parent link="base"/>
    <child link="arm_4"/>
    <origin rpy="1.5707963267948966 0 2.840073158848939" xyz="-0.18257426916928374 0.056780949598451896 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-3.141592653589793" upper="3.141592653589793" velocity="20"/>
  </joint>
  <link name="arm_4">
    <inertial>
      <origin rpy="0 0 0" xyz="0.125 0 0"/>
      <mass value="0.21205750411731106"/>
      <inertia ixx="1.0602875205865554e-05" ixy="0" ixz="0" iyy="0.0011097676048805944" iyz="0" izz="0.0011097676048805944"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
      <material name="arm"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="ujoint_4_a" type="revolute">
    <parent link="arm_4"/>
    <child link="cross_4"/>
    <origin rpy="0 0 0" xyz="0.25 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="cross_4">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0" ixz="0" iyy="0.0" iyz="0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="ujoint_4_b" type="revolute">
    <parent link="cross_4"/>
    <child link="rod_4"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="rod_4">
    <inertial>
      <origin rpy="0 0 0" xyz="0.2081 0 0"/>
      <mass value="0.35303333285449945"/>
      <inertia ixx="1.7651666642724974e-05" ixy="0" ixz="0" iyy="0.005104933776520409" iyz="0" izz="0.005104933776520409"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <link name="rod_tip_4">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="rod_tip_4_joint" type="fixed">
    <parent link="rod_4"/>
    <child link="rod_tip_4"/>
    <origin rpy="0 0 0" xyz="0.4162 0 0"/>
  </joint>
  <joint name="motor_5" type="revolute">
    <parent link="base"/>
    <child link="arm_5"/>
    <origin rpy="1.5707963267948966 0 -2.840073158848939" xyz="-0.18257426916928374 -0.056780949598451896 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-3.141592653589793" upper="3.141592653589793" velocity="20"/>
  </joint>
  <link name="arm_5">
    <inertial>
      <origin rpy="0 0 0" xyz="0.125 0 0"/>
      <mass value="0.21205750411731106"/>
      <inertia ixx="1.0602875205865554e-05" ixy="0" ixz="0" iyy="0.0011097676048805944" iyz="0" izz="0.0011097676048805944"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
      <material name="arm"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="ujoint_5_a" type="revolute">
    <parent link="arm_5"/>
    <child link="cross_5"/>
    <origin rpy="0 0 0" xyz="0.25 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="cross_5">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0" ixz="0" iyy="0.0" iyz="0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="ujoint_5_b" type="revolute">
    <parent link="cross_5"/>
    <child link="rod_5"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="rod_5">
    <inertial>
      <origin rpy="0 0 0" xyz="0.2081 0 0"/>
      <mass value="0.35303333285449945"/>
      <inertia ixx="1.7651666642724974e-05" ixy="0" ixz="0" iyy="0.005104933776520409" iyz="0" izz="0.005104933776520409"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <link name="rod_tip_5">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="rod_tip_5_joint" type="fixed">
    <parent link="rod_5"/>
    <child link="rod_tip_5"/>
    <origin rpy="0 0 0" xyz="0.4162 0 0"/>
  </joint>
  <joint name="motor_6" type="revolute">
    <parent link="base"/>
    <child link="arm_6"/>
    <origin rpy="1.5707963267948966 0 -1.3487170459374513" xyz="0.042113389781378796 -0.18650442997720365 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-3.141592653589793" upper="3.141592653589793" velocity="20"/>
  </joint>
  <link name="arm_6">
    <inertial>
      <origin rpy="0 0 0" xyz="0.125 0 0"/>
      <mass value="0.21205750411731106"/>
      <inertia ixx="1.0602875205865554e-05" ixy="0" ixz="0" iyy="0.0011097676048805944" iyz="0" izz="0.0011097676048805944"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
      <material name="arm"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.125 0 0"/>
      <geometry>
        <cylinder length="0.25" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="ujoint_6_a" type="revolute">
    <parent link="arm_6"/>
    <child link="cross_6"/>
    <origin rpy="0 0 0" xyz="0.25 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="cross_6">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0" ixz="0" iyy="0.0" iyz="0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="ujoint_6_b" type="revolute">
    <parent link="cross_6"/>
    <child link="rod_6"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0" lower="-3.141592653589793" upper="3.141592653589793" velocity="100"/>
  </joint>
  <link name="rod_6">
    <inertial>
      <origin rpy="0 0 0" xyz="0.2081 0 0"/>
      <mass value="0.35303333285449945"/>
      <inertia ixx="1.7651666642724974e-05" ixy="0" ixz="0" iyy="0.005104933776520409" iyz="0" izz="0.005104933776520409"/>
    </inertial>
    <visual>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin rpy="0 1.5707963267948966 0" xyz="0.2081 0 0"/>
      <geometry>
        <cylinder length="0.4162" radius="0.01"/>
      </geometry>
    </collision>
  </link>
  <link name="rod_tip_6">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="rod_tip_6_joint" type="fixed">
    <parent link="rod_6"/>
    <child link="rod_tip_6"/>
    <origin rpy="0 0 0" xyz="0.4162 0 0"/>
  </joint>
</robot>
