# The default robot: a 4-axis SCARA in the layout of the seed paper's "FARA" (D-H Table 1).
#
# The seed paper gives no dimensions, masses or inertias. The numbers below are
# REPRESENTATIVE values for a mid-size SCARA (0.6 m reach, 3 kg rated payload), chosen to be
# physically consistent; they are not the manufacturer's data.
#
# Units are written into every key: mm, deg, kg, kg·m², N, N·m, s.
# Joint vector: q = (θ1 [deg], θ2 [deg], d3 [mm], θ4 [deg]).
#   d3 is the quill's stroke DOWNWARD from its top position (0 = fully up), so the tool tip
#   height is z = base_height - d3 - tool_length.
#   Tool roll in world coordinates: roll = θ1 + θ2 - θ4 (seed eq. 4.d).
format: scara-robot/1
name: FARA 4-axis SCARA (representative)

geometry:
  base_height_mm: 420     # d1: height of the quill's top flange above the floor, d3 = 0
  link1_mm: 325           # L1: joint 1 axis to joint 2 axis
  link2_mm: 275           # L2: joint 2 axis to the quill axis
  tool_length_mm: 60      # d4: quill flange to the tool centre point

links:                    # inertia about the vertical axis through the link's centre of mass
  link1: {mass_kg: 9.0, com_mm: 150, izz_kgm2: 0.090}
  link2: {mass_kg: 5.5, com_mm: 130, izz_kgm2: 0.045}
  quill: {mass_kg: 1.2, izz_kgm2: 0.0008}        # the vertical spline shaft (joint 3)
  tool:  {mass_kg: 0.6, izz_kgm2: 0.0006}        # the rotating flange and gripper (joint 4)

payload: {mass_kg: 0.0, izz_kgm2: 0.0}           # carried part, changed by programs

# Collision bodies (docs/robot-file.md): vertical prisms, checked and drawn at exactly these
# sizes (no hidden padding; the workcell's margin_mm is the safety distance).
bodies:
  base:    {radius_mm: 70, height_mm: 420}       # column on joint 1's axis, floor to link 1
  link1:   {radius_mm: 47, z_mm: [420, 454]}     # stadium: joint 1 axis to joint 2 axis
  link2:   {radius_mm: 36, z_mm: [454, 488]}     # stadium: joint 2 axis to the quill axis
  quill:   {radius_mm: 14, length_mm: 330}       # from the flange (z = 420 - d3) upward
  tool:    {shape: cylinder, radius_mm: 25}      # from the flange down to the tool centre point
  payload: {size_mm: [30, 30, 20]}               # the carried part: top face at the tool centre point

gravity_m_s2: 9.81

joints:
  j1:
    type: revolute
    min_deg: -132
    max_deg: 132
    max_velocity_deg_s: 300
    max_acceleration_deg_s2: 1200
    max_torque_nm: 150
    viscous_nm_s_rad: 0.8
    coulomb_nm: 1.5
  j2:
    type: revolute
    min_deg: -145
    max_deg: 145
    max_velocity_deg_s: 450
    max_acceleration_deg_s2: 2000
    max_torque_nm: 60
    viscous_nm_s_rad: 0.4
    coulomb_nm: 0.8
  j3:
    type: prismatic
    min_mm: 0
    max_mm: 250
    max_velocity_mm_s: 1100
    max_acceleration_mm_s2: 8000
    max_force_n: 250
    viscous_n_s_m: 20.0
    coulomb_n: 4.0
  j4:
    type: revolute
    min_deg: -360
    max_deg: 360
    max_velocity_deg_s: 1800
    max_acceleration_deg_s2: 12000
    max_torque_nm: 6
    viscous_nm_s_rad: 0.01
    coulomb_nm: 0.05
