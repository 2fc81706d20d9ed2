# The default workcell around the bundled FARA robot (format scara-workcell/1).
#
# World coordinates in mm: origin on the floor at the robot's joint-1 axis, z up.
# The robot reaches 190..600 mm from its axis (inner dead zone set by joint 2's limits) and
# the tool centre point moves between z = 110 mm (quill down) and z = 360 mm (quill up).
# Everything the tool must touch is placed inside that annulus and above z = 110 mm.
#
# Keys per object:
#   name         unique name (used by programs and highlights)
#   shape        box | cylinder
#   role         table | feeder | pallet | part | fixture | obstacle   (default obstacle)
#   position_mm  [x, y, z] centre of the object's BOTTOM face
#   yaw_deg      turn about the vertical (default 0)
#   box:         size_mm [x, y, z]; grid [rows, columns] of pockets on the top face (optional)
#   cylinder:    radius_mm, height_mm
#   margin_mm    this object's safety margin (default the cell's margin_mm below)
# keep_out: an optional list of zones (box or cylinder, the same keys without role and grid)
# that no robot body may enter. Every key: docs/workcell-file.md.
format: scara-workcell/1
name: Default pick-and-place cell
margin_mm: 5                     # a robot body nearer than this to an object is a clearance warning

objects:
  - name: table
    shape: box
    role: table
    position_mm: [420, 0, 0]
    size_mm: [400, 900, 100]     # top at z = 100 mm, 10 mm below the tool's lowest point

  - name: feeder
    shape: cylinder
    role: feeder
    position_mm: [350, 300, 100] # stands on the table; 461 mm from the robot's axis
    radius_mm: 60
    height_mm: 60                # top at z = 160 mm

  - name: part
    shape: box
    role: part
    position_mm: [350, 300, 160] # waiting on the feeder
    size_mm: [30, 30, 20]

  - name: pallet
    shape: box
    role: pallet
    position_mm: [400, -250, 100] # 472 mm from the axis; corners 361..577 mm
    size_mm: [160, 160, 20]      # top at z = 120 mm
    grid: [3, 3]
