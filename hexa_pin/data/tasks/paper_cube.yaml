# The standard pick-and-place cycle (standard.yaml) scaled by 0.3 to fit inside the paper's
# cube (side 0.1 m, centre (0, 0, 0.30) m): 7.5 mm up, 91.5 mm across, 7.5 mm down, and back,
# along x and centred on the cube's centre, pick and place points at z = 0.30 m.
# Base frame: origin at the base centre, z from the base toward the platform (so "up" is -z).
# Corners blended C² over 3.75 mm either side (0.3 x 12.5 mm, hexa_pin.cycle.path).
# Payload, mounting and motor as in standard.yaml.
name: standard cycle scaled by 0.3 into the paper's cube (7.5 mm up, 91.5 mm across, 7.5 mm down, and back)
path:
  waypoints_m:
    - [-0.04575, 0.0, 0.3000]
    - [-0.04575, 0.0, 0.2925]
    - [ 0.04575, 0.0, 0.2925]
    - [ 0.04575, 0.0, 0.3000]
  blend_m: 0.00375
  back: true
  dwell_s: 0.0
payload:
  mass_kg: 0.5
  com_m: [0.0, 0.0, 0.02]
  inertia_kg_m2: [1.79e-4, 1.79e-4, 2.25e-4]
gravity_m_s2: [0.0, 0.0, 9.81]
motor:
  peak_torque_Nm: 38.2
  max_speed_rad_s: 31.4
  # rms_torque_Nm: 12.7   # the servo's rated torque x 10: uncomment to hold the cycle to its
  #                       # thermal limit (the time-optimal motion slowed uniformly)
  rotor_inertia_kg_m2: 3.4e-3
