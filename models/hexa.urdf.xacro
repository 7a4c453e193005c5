<?xml version="1.0"?>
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

  Conventions: base frame at the base centre, z toward the platform, x on the bisector of the
  first hinge pair. Leg i (1..6) frame at B_i has axes (e_i, z, h_i), h_i = e_i x z, so the
  motor joint turns about local z and the arm lies along local x from B_i to U_i.
  Universal joint at U_i: ujoint_i_a about h_i (local z, fixed in the arm), then ujoint_i_b
  about the cross link's local y, which is normal to h_i and, at every configuration, to the
  rod (rod = local x of rod_i). At zero U-joint angles the rod continues the arm; angles
  (a, b) give the rod direction Rz(a) Ry(b) x in arm axes, so b = +-90 deg (rod parallel to
  h_i) is the joint's own singularity. The platform (disc centred on its frame, spherical
  joints in its z = 0 plane) hangs on a floating joint from the base.
-->
<robot name="hexa" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="r_B" default="0.1912"/>
  <xacro:arg name="r_P" default="0.1498"/>
  <xacro:arg name="theta_P" default="119.9891"/>
  <xacro:arg name="l1" default="0.25"/>
  <xacro:arg name="l2" default="0.4162"/>
  <xacro:arg name="layout" default="radial"/>
  <xacro:arg name="link_radius" default="0.01"/>
  <xacro:arg name="plate_thickness" default="0.01"/>
  <xacro:arg name="density" default="2700"/>
  <xacro:arg name="cross_mass" default="0"/>

  <!-- $(arg x) values are strings: convert once, here. -->
  <xacro:property name="r_B" value="${float(xacro.arg('r_B'))}"/>
  <xacro:property name="r_P" value="${float(xacro.arg('r_P'))}"/>
  <xacro:property name="theta_P" value="${radians(float(xacro.arg('theta_P')))}"/>
  <xacro:property name="l1" value="${float(xacro.arg('l1'))}"/>
  <xacro:property name="l2" value="${float(xacro.arg('l2'))}"/>
  <xacro:property name="layout" value="${xacro.arg('layout')}"/>
  <xacro:property name="r" value="${float(xacro.arg('link_radius'))}"/>
  <xacro:property name="t" value="${float(xacro.arg('plate_thickness'))}"/>
  <xacro:property name="rho" value="${float(xacro.arg('density'))}"/>
  <xacro:property name="m_cross" value="${float(xacro.arg('cross_mass'))}"/>

  <xacro:if value="${layout not in ('radial', 'tangential')}">
    ${xacro.fatal('layout=' + layout + ' is not one of radial, tangential')}
  </xacro:if>

  <!-- eq. 2: equal chords on base and platform give theta_B -->
  <xacro:property name="theta_B" value="${2 * asin(r_P * sin(theta_P / 2) / r_B)}"/>
  <xacro:property name="m_arm" value="${rho * pi * r**2 * l1}"/>
  <xacro:property name="m_rod" value="${rho * pi * r**2 * l2}"/>
  <xacro:property name="m_plate" value="${rho * pi * r_P**2 * t}"/>

  <material name="arm"><color rgba="0.25 0.45 0.8 1"/></material>
  <material name="rod"><color rgba="0.8 0.8 0.8 1"/></material>
  <material name="plate"><color rgba="0.9 0.55 0.2 1"/></material>

  <!-- A solid cylinder along local x from 0 to `length`: visual, collision, true inertia. -->
  <xacro:macro name="bar" params="length mass material">
    <inertial>
      <origin xyz="${length / 2} 0 0" rpy="0 0 0"/>
      <mass value="${mass}"/>
      <inertia ixx="${mass * r**2 / 2}" ixy="0" ixz="0"
               iyy="${mass * (3 * r**2 + length**2) / 12}" iyz="0"
               izz="${mass * (3 * r**2 + length**2) / 12}"/>
    </inertial>
    <visual>
      <origin xyz="${length / 2} 0 0" rpy="0 ${pi / 2} 0"/>
      <geometry><cylinder radius="${r}" length="${length}"/></geometry>
      <material name="${material}"/>
    </visual>
    <collision>
      <origin xyz="${length / 2} 0 0" rpy="0 ${pi / 2} 0"/>
      <geometry><cylinder radius="${r}" length="${length}"/></geometry>
    </collision>
  </xacro:macro>

  <!-- A massless link carrying a named frame. -->
  <xacro:macro name="frame" params="name parent xyz">
    <link name="${name}"/>
    <joint name="${name}_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
    </joint>
  </xacro:macro>

  <!-- Leg i: offset/sign place its joints at offset + sign*theta/2 on each plate (eqs. 7, 9). -->
  <xacro:macro name="leg" params="i offset sign">
    <xacro:property name="a_B" value="${radians(offset) + sign * theta_B / 2}"/>
    <xacro:property name="a_P" value="${radians(offset) + sign * theta_P / 2}"/>
    <xacro:property name="heading" value="${a_B if layout == 'radial' else a_B + sign * pi / 2}"/>

    <joint name="motor_${i}" type="revolute">
      <parent link="base"/>
      <child link="arm_${i}"/>
      <origin xyz="${r_B * cos(a_B)} ${r_B * sin(a_B)} 0" rpy="${pi / 2} 0 ${heading}"/>
      <axis xyz="0 0 1"/>
      <limit lower="${-pi}" upper="${pi}" effort="100" velocity="20"/>
    </joint>
    <link name="arm_${i}">
      <xacro:bar length="${l1}" mass="${m_arm}" material="arm"/>
    </link>

    <joint name="ujoint_${i}_a" type="revolute">
      <parent link="arm_${i}"/>
      <child link="cross_${i}"/>
      <origin xyz="${l1} 0 0" rpy="0 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="${-pi}" upper="${pi}" effort="0" velocity="100"/>
    </joint>
    <link name="cross_${i}">
      <inertial>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <mass value="${m_cross}"/>
        <inertia ixx="${m_cross * r**2 / 2}" ixy="0" ixz="0" iyy="${m_cross * r**2 / 2}" iyz="0"
                 izz="${m_cross * r**2 / 2}"/>
      </inertial>
    </link>

    <joint name="ujoint_${i}_b" type="revolute">
      <parent link="cross_${i}"/>
      <child link="rod_${i}"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${-pi}" upper="${pi}" effort="0" velocity="100"/>
    </joint>
    <link name="rod_${i}">
      <xacro:bar length="${l2}" mass="${m_rod}" material="rod"/>
    </link>

    <xacro:frame name="rod_tip_${i}" parent="rod_${i}" xyz="${l2} 0 0"/>
    <xacro:frame name="platform_anchor_${i}" parent="platform"
                 xyz="${r_P * cos(a_P)} ${r_P * sin(a_P)} 0"/>
  </xacro:macro>

  <link name="base"/>

  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="${m_plate}"/>
      <inertia ixx="${m_plate * (3 * r_P**2 + t**2) / 12}" ixy="0" ixz="0"
               iyy="${m_plate * (3 * r_P**2 + t**2) / 12}" iyz="0" izz="${m_plate * r_P**2 / 2}"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="${r_P}" length="${t}"/></geometry>
      <material name="plate"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="${r_P}" length="${t}"/></geometry>
    </collision>
  </link>

  <xacro:leg i="1" offset="0" sign="-1"/>
  <xacro:leg i="2" offset="0" sign="1"/>
  <xacro:leg i="3" offset="120" sign="-1"/>
  <xacro:leg i="4" offset="120" sign="1"/>
  <xacro:leg i="5" offset="-120" sign="-1"/>
  <xacro:leg i="6" offset="-120" sign="1"/>
</robot>
