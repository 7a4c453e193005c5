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
  <xacro:arg name="mount" default="ceiling"/>
  <xacro:arg name="part" default="all"/>

  <!-- Refuse an argument this file does not declare. xacro offers no list of the arguments
       given; $(eval) sees them as its locals' `_args` (xacro's substitution-args wrapper),
       reached through a property because the $(...) lexer stops at the first ')'. -->
  <xacro:property name="_known" value="${'r_B r_P theta_P l1 l2 layout link_radius plate_thickness density cross_mass mount part'.split()}"/>
  <xacro:property name="_given_code" value="' '.join(sorted(vars()._args))"/>
  <xacro:property name="_given" value="$(eval ${_given_code})"/>
  <xacro:property name="_unknown" value="${[n for n in str(_given).split() if n not in _known]}"/>
  <xacro:if value="${_unknown}">
    ${xacro.fatal('unknown argument(s) ' + ', '.join(_unknown) + '; known: ' + ', '.join(_known))}
  </xacro:if>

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
  <xacro:property name="mount" value="${xacro.arg('mount')}"/>
  <xacro:property name="part" value="${xacro.arg('part')}"/>

  <xacro:if value="${layout not in ('radial', 'tangential')}">
    ${xacro.fatal('layout=' + layout + ' is not one of radial, tangential')}
  </xacro:if>
  <xacro:if value="${mount not in ('ceiling', 'floor')}">
    ${xacro.fatal('mount=' + mount + ' is not one of ceiling, floor')}
  </xacro:if>
  <xacro:if value="${part not in ('all', 'legs', 'platform')}">
    ${xacro.fatal('part=' + part + ' is not one of all, legs, platform')}
  </xacro:if>
  <!-- hexa_pin.design's bounds: MIN_LENGTH, MAX_LENGTH, MIN_DENSITY, MAX_DENSITY,
       THETA_P_MAX_DEG (nan fails every comparison, so it is refused too) -->
  <xacro:macro name="in_range" params="name value lo hi unit">
    <xacro:unless value="${lo &lt;= value &lt;= hi}">
      ${xacro.fatal(name + '=' + str(value) + ' ' + unit + ' is outside [' + str(lo) + ', ' + str(hi) + ']')}
    </xacro:unless>
  </xacro:macro>
  <xacro:in_range name="r_B" value="${r_B}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="r_P" value="${r_P}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="l1" value="${l1}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="l2" value="${l2}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="link_radius" value="${r}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="plate_thickness" value="${t}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="density" value="${rho}" lo="0.001" hi="100000" unit="kg/m^3"/>
  <xacro:in_range name="cross_mass" value="${m_cross}" lo="0" hi="100000" unit="kg"/>
  <xacro:unless value="${0 &lt; float(xacro.arg('theta_P')) &lt;= 120 + 1e-9}">
    ${xacro.fatal('theta_P=' + xacro.arg('theta_P') + ' deg is outside (0, 120] deg')}
  </xacro:unless>
  <xacro:if value="${r_P * sin(theta_P / 2) > r_B}">
    ${xacro.fatal('no theta_B for r_B=' + str(r_B) + ' m: the platform pair\'s half chord r_P*sin(theta_P/2)=' + str(r_P * sin(theta_P / 2)) + ' m exceeds r_B (eq. 2)')}
  </xacro:if>
  <xacro:unless value="${2 * r &lt; min(l1, l2)}">
    ${xacro.fatal('link_radius=' + str(r) + ' m is too thick for links of l1=' + str(l1) + ' m, l2=' + str(l2) + ' m (need 2*radius below both)')}
  </xacro:unless>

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

  <!-- The explicit zero inertial of a link that only names a frame. -->
  <xacro:macro name="no_mass">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </xacro:macro>

  <!-- A massless link carrying a named frame. -->
  <xacro:macro name="frame" params="name parent xyz">
    <link name="${name}"><xacro:no_mass/></link>
    <joint name="${name}_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
    </joint>
  </xacro:macro>

  <!-- Leg i: offset/sign place its joints at offset + sign*theta/2 on each plate (eqs. 7, 9). -->
  <xacro:macro name="leg" params="i offset sign">
    <xacro:property name="a_B" value="${radians(offset) + sign * theta_B / 2}"/>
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
  </xacro:macro>

  <xacro:macro name="anchor" params="i offset sign">
    <xacro:property name="a_P" value="${radians(offset) + sign * theta_P / 2}"/>
    <xacro:frame name="platform_anchor_${i}" parent="platform"
                 xyz="${r_P * cos(a_P)} ${r_P * sin(a_P)} 0"/>
  </xacro:macro>

  <xacro:if value="${part != 'platform'}">
    <link name="world"/>
    <joint name="world_joint" type="fixed">
      <parent link="world"/>
      <child link="base"/>
      <origin xyz="0 0 0" rpy="${pi if mount == 'ceiling' else 0} 0 0"/>
    </joint>
    <link name="base"><xacro:no_mass/></link>
  </xacro:if>

  <xacro:if value="${part == 'all'}">
    <joint name="platform_joint" type="floating">
      <parent link="base"/>
      <child link="platform"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </joint>
  </xacro:if>
  <xacro:if value="${part != 'legs'}">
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
    <xacro:anchor i="1" offset="0" sign="-1"/>
    <xacro:anchor i="2" offset="0" sign="1"/>
    <xacro:anchor i="3" offset="120" sign="-1"/>
    <xacro:anchor i="4" offset="120" sign="1"/>
    <xacro:anchor i="5" offset="-120" sign="-1"/>
    <xacro:anchor i="6" offset="-120" sign="1"/>
  </xacro:if>

  <xacro:if value="${part != 'platform'}">
    <xacro:leg i="1" offset="0" sign="-1"/>
    <xacro:leg i="2" offset="0" sign="1"/>
    <xacro:leg i="3" offset="120" sign="-1"/>
    <xacro:leg i="4" offset="120" sign="1"/>
    <xacro:leg i="5" offset="-120" sign="-1"/>
    <xacro:leg i="6" offset="-120" sign="1"/>
  </xacro:if>
</robot>
