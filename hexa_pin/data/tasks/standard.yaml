# The industry's pick-and-place benchmark for Delta and Hexa robots: 25 mm up, 305 mm
# across, 25 mm down, and back along the same path, at rest at both ends.
# Base frame: origin at the base centre, z from the base toward the platform (so "up" is -z);
# the move runs along x, centred on the axis, its pick and place points on the plane
# z = 0.35 m (the bottom of the paper's cube).
# Corners blended C² over 12.5 mm either side (hexa_pin.cycle.path): half the rise, so the path
# leaves and meets the pick and place points vertically and is straight at 25 mm height
# from x = -140 to +140 mm.
name: standard cycle (25 mm up, 305 mm across, 25 mm down, and back)
path:
  waypoints_m:
    - [-0.1525, 0.0, 0.350]
    - [-0.1525, 0.0, 0.325]
    - [ 0.1525, 0.0, 0.325]
    - [ 0.1525, 0.0, 0.350]
  blend_m: 0.0125
  back: true
  dwell_s: 0.0
# 0.5 kg at 20 mm below the platform's centre (a gripper and a part): a solid cylinder of
# radius 30 mm and height 40 mm
payload:
  mass_kg: 0.5
  com_m: [0.0, 0.0, 0.02]
  inertia_kg_m2: [1.79e-4, 1.79e-4, 2.25e-4]
# ceiling-mounted: gravity along +z
gravity_m_s2: [0.0, 0.0, 9.81]
# a 400 W servo (rated 1.27 N m, peak 3.82 N m, 3000 rpm, rotor 0.34e-4 kg m^2) through a
# 10:1 gearbox, at the arm (gearbox losses and inertia left out)
motor:
  peak_torque_Nm: 38.2
  max_speed_rad_s: 31.4
  # rms_torque_Nm: 12.7   # the servo's rated torque x 10: uncomment to hold the cycle to its
  #                       # thermal limit (the time-optimal motion slowed uniformly)
  rotor_inertia_kg_m2: 3.4e-3
