<?xml version="1.0"?>
<!--
  Clavel Delta (3 x R-(SS)2: a rotary arm driving a parallelogram of two rods) as a TREE URDF;
  the six loop closures (rod tip == platform anchor, spherical joints) live beside it.

  Standalone use (any xacro front end), e.g. the default design:
    xacro delta.urdf.xacro r_B:=0.2 r_P:=0.05 l_a:=0.35 l_b:=0.8 w:=0.1 > delta.urdf
  hexa-pin renders it from Python (hexa_pin.families.delta.model) and writes Gepetto's
  robot.yaml next to it: six 3D point closures rod_tip_k == platform_anchor_k, motors 1..3.

  Arguments (lengths [m], density [kg/m^3]):
    r_B r_P l_a l_b w       the design vector: base radius (motor axes), platform radius
                            (centre of each rod pair's platform hinge line), arm length,
                            rod length, parallelogram width (distance between the two rods)
    link_radius plate_thickness density   physical data (solid cylinders, solid disc)
    mount                   ceiling | floor: how the base is placed in `world` (below)
  Values hexa_pin.families.delta.design.DeltaDesign refuses are refused here too
  (xacro.fatal), with its ranges; so is an argument this file does not declare.

  Default design: sized to an ABB IRB 360-1/1130 FlexPicker (its product specification gives
  a working range of 1130 mm diameter and 250 mm height); ABB publishes no link lengths, so
  r_B = 0.2 m, r_P = 0.05 m, l_a = 0.35 m, l_b = 0.8 m, w = 0.1 m are this project's choice
  for that envelope, not ABB's numbers.

  Conventions: base frame at the base centre, z toward the platform. Arm i (1..3) sits at
  phi_i = 0, 120, 240 deg about z: its motor axis passes through A_i = r_B e_i,
  e_i = (cos phi_i, sin phi_i, 0), along a_i = e_i x z; the motor joint frame has axes
  (e_i, z, a_i), so the motor turns about local z and the arm lies along local x (theta = 0:
  arm horizontal and radial; theta > 0 turns it toward the platform).
  Each arm ends in an elbow bar of length w along a_i (a body of its own, fixed to the arm),
  carrying rods 2i-1 (at -w/2 along a_i) and 2i (at +w/2). The platform (disc centred on its
  frame) carries the anchors r_P e_i -+ (w/2) a_i in its z = 0 plane and hangs on a floating
  joint `platform_joint` from the base; at every closed configuration its axes are the base's.

  The rod's joint at the elbow: a spherical joint's third freedom, the rod's spin about its
  own axis, is idle in an S-S rod and the closures cannot fix it (the tree would have 9
  freedoms, not 3). So the elbow end is a universal joint: elbow_k_a about a_i (local z of
  the arm, the parallelogram's hinge axis), then elbow_k_b about the cross link's local y,
  normal to a_i and to the rod (rod = local x of rod_k); at zero angles the rod continues the
  arm. The platform end is the point closure (a spherical joint). The rod's spin is then the
  universal joint's, which the analytic model carries exactly.

  Mounting (REP 103: `world` z up): the root link `world` holds `base` by the fixed joint
  `world_joint`, turned by pi about x for mount:=ceiling (gravity +9.81 along base z) and not
  at all for mount:=floor (-9.81 along base z). Frame links carry an explicit zero inertial.
-->
<robot name="delta" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="r_B" default="0.2"/>
  <xacro:arg name="r_P" default="0.05"/>
  <xacro:arg name="l_a" default="0.35"/>
  <xacro:arg name="l_b" default="0.8"/>
  <xacro:arg name="w" default="0.1"/>
  <xacro:arg name="link_radius" default="0.01"/>
  <xacro:arg name="plate_thickness" default="0.01"/>
  <xacro:arg name="density" default="2700"/>
  <xacro:arg name="mount" default="ceiling"/>

  <!-- Refuse an argument this file does not declare (as hexa.urdf.xacro does). -->
  <xacro:property name="_known" value="${'r_B r_P l_a l_b w link_radius plate_thickness density mount'.split()}"/>
  <xacro:property name="_given_code" value="' '.join(sorted(vars()._args))"/>
  <xacro:property name="_given" value="$(eval ${_given_code})"/>
  <xacro:property name="_unknown" value="${[n for n in str(_given).split() if n not in _known]}"/>
  <xacro:if value="${_unknown}">
    ${xacro.fatal('unknown argument(s) ' + ', '.join(_unknown) + '; known: ' + ', '.join(_known))}
  </xacro:if>

  <xacro:property name="r_B" value="${float(xacro.arg('r_B'))}"/>
  <xacro:property name="r_P" value="${float(xacro.arg('r_P'))}"/>
  <xacro:property name="l_a" value="${float(xacro.arg('l_a'))}"/>
  <xacro:property name="l_b" value="${float(xacro.arg('l_b'))}"/>
  <xacro:property name="w" value="${float(xacro.arg('w'))}"/>
  <xacro:property name="r" value="${float(xacro.arg('link_radius'))}"/>
  <xacro:property name="t" value="${float(xacro.arg('plate_thickness'))}"/>
  <xacro:property name="rho" value="${float(xacro.arg('density'))}"/>
  <xacro:property name="mount" value="${xacro.arg('mount')}"/>

  <xacro:if value="${mount not in ('ceiling', 'floor')}">
    ${xacro.fatal('mount=' + mount + ' is not one of ceiling, floor')}
  </xacro:if>
  <!-- DeltaDesign's bounds: MIN_LENGTH, MAX_LENGTH, MIN_DENSITY, MAX_DENSITY (nan fails
       every comparison, so it is refused too) -->
  <xacro:macro name="in_range" params="name value lo hi unit">
    <xacro:unless value="${lo &lt;= value &lt;= hi}">
      ${xacro.fatal(name + '=' + str(value) + ' ' + unit + ' is outside [' + str(lo) + ', ' + str(hi) + ']')}
    </xacro:unless>
  </xacro:macro>
  <xacro:in_range name="r_B" value="${r_B}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="r_P" value="${r_P}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="l_a" value="${l_a}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="l_b" value="${l_b}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="w" value="${w}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="link_radius" value="${r}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="plate_thickness" value="${t}" lo="0.0001" hi="100" unit="m"/>
  <xacro:in_range name="density" value="${rho}" lo="0.001" hi="100000" unit="kg/m^3"/>
  <xacro:unless value="${2 * r &lt; min(l_a, l_b, w)}">
    ${xacro.fatal('link_radius=' + str(r) + ' m is too thick for l_a=' + str(l_a) + ' m, l_b=' + str(l_b) + ' m, w=' + str(w) + ' m (need 2*radius below all three)')}
  </xacro:unless>

  <xacro:property name="m_arm" value="${rho * pi * r**2 * l_a}"/>
  <xacro:property name="m_elbow" value="${rho * pi * r**2 * w}"/>
  <xacro:property name="m_rod" value="${rho * pi * r**2 * l_b}"/>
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

  <xacro:macro name="no_mass">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </xacro:macro>

  <xacro:macro name="frame" params="name parent xyz">
    <link name="${name}"><xacro:no_mass/></link>
    <joint name="${name}_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
    </joint>
  </xacro:macro>

  <!-- Rod k on arm i, at `side` (-1 or +1) times w/2 along the motor axis (arm local z). -->
  <xacro:macro name="rod" params="i k side">
    <joint name="elbow_${k}_a" type="revolute">
      <parent link="arm_${i}"/>
      <child link="cross_${k}"/>
      <origin xyz="${l_a} 0 ${side * w / 2}" rpy="0 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="${-pi}" upper="${pi}" effort="0" velocity="100"/>
    </joint>
    <link name="cross_${k}"><xacro:no_mass/></link>
    <joint name="elbow_${k}_b" type="revolute">
      <parent link="cross_${k}"/>
      <child link="rod_${k}"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${-pi}" upper="${pi}" effort="0" velocity="100"/>
    </joint>
    <link name="rod_${k}">
      <xacro:bar length="${l_b}" mass="${m_rod}" material="rod"/>
    </link>
    <xacro:frame name="rod_tip_${k}" parent="rod_${k}" xyz="${l_b} 0 0"/>
  </xacro:macro>

  <xacro:macro name="arm" params="i phi">
    <xacro:property name="a" value="${radians(phi)}"/>
    <joint name="motor_${i}" type="revolute">
      <parent link="base"/>
      <child link="arm_${i}"/>
      <origin xyz="${r_B * cos(a)} ${r_B * sin(a)} 0" rpy="${pi / 2} 0 ${a}"/>
      <axis xyz="0 0 1"/>
      <limit lower="${-pi}" upper="${pi}" effort="100" velocity="20"/>
    </joint>
    <link name="arm_${i}">
      <xacro:bar length="${l_a}" mass="${m_arm}" material="arm"/>
    </link>
    <!-- the elbow bar: a solid cylinder along the motor axis, centred at the arm's tip -->
    <joint name="elbow_bar_${i}_joint" type="fixed">
      <parent link="arm_${i}"/>
      <child link="elbow_bar_${i}"/>
      <origin xyz="${l_a} 0 0" rpy="0 0 0"/>
    </joint>
    <link name="elbow_bar_${i}">
      <inertial>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <mass value="${m_elbow}"/>
        <inertia ixx="${m_elbow * (3 * r**2 + w**2) / 12}" ixy="0" ixz="0"
                 iyy="${m_elbow * (3 * r**2 + w**2) / 12}" iyz="0" izz="${m_elbow * r**2 / 2}"/>
      </inertial>
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry><cylinder radius="${r}" length="${w}"/></geometry>
        <material name="arm"/>
      </visual>
    </link>
    <xacro:rod i="${i}" k="${2 * i - 1}" side="-1"/>
    <xacro:rod i="${i}" k="${2 * i}" side="1"/>
  </xacro:macro>

  <xacro:macro name="anchor" params="k phi side">
    <xacro:property name="a" value="${radians(phi)}"/>
    <!-- r_P e + side (w/2) a, with a = e x z = (sin phi, -cos phi, 0) -->
    <xacro:frame name="platform_anchor_${k}" parent="platform"
                 xyz="${r_P * cos(a) + side * w / 2 * sin(a)} ${r_P * sin(a) - side * w / 2 * cos(a)} 0"/>
  </xacro:macro>

  <link name="world"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="${pi if mount == 'ceiling' else 0} 0 0"/>
  </joint>
  <link name="base"><xacro:no_mass/></link>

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
  <xacro:anchor k="1" phi="0" side="-1"/>
  <xacro:anchor k="2" phi="0" side="1"/>
  <xacro:anchor k="3" phi="120" side="-1"/>
  <xacro:anchor k="4" phi="120" side="1"/>
  <xacro:anchor k="5" phi="240" side="-1"/>
  <xacro:anchor k="6" phi="240" side="1"/>

  <xacro:arm i="1" phi="0"/>
  <xacro:arm i="2" phi="120"/>
  <xacro:arm i="3" phi="240"/>
</robot>
