' pick_place.prg - a pick-and-place cycle with JUMP (the SCARA gate motion) and a payload
' change: the part picked from the feeder changes the dynamics the simulation sees.

SPEED 80
ACCEL 60
LIMZ 300                    ' JUMP rises to z = 300 mm, clear of the feeder and the pallet
PART_KG = 0.4               ' the part's mass
PART_IZZ = 0.0002           ' and its moment of inertia about the quill (kg m^2)
PLACE = PALLET_FIRST + XY(53.333, -53.333, 0, 90)    ' the pallet's middle pocket, turned 90 deg

GO PICK + Z(50)
FOR CYCLE = 1 TO 2
  JUMP PICK                 ' up to LIMZ, across, down onto the part
  DELAY 0.2                 ' close the gripper
  PAYLOAD PART_KG, PART_IZZ
  JUMP PLACE
  DELAY 0.2                 ' open the gripper
  PAYLOAD 0
  PRINT "cycle ", CYCLE, " done at ", HERE
NEXT CYCLE
DISPLAY
HOME
