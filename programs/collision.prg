' collision.prg - a collision and its fix, in the default cell (the feeder, the part on it,
' the pallet on the table). Check it with
'   scara-tui check programs/collision.prg
'
' The gripper waits low beside the feeder. A GO from there to the part sweeps sideways
' through the feeder's side: uncomment the GO below and the check stops at its line, names
' the two bodies (the tool against the feeder), the time, the depth and the pose, and hints
' the JUMP that would clear it. The fix is that JUMP, with LIMZ AUTO: it rises only as high
' as it must to clear the feeder and the part by their margin, and no higher, which is
' faster than a fixed LIMZ at the top of the stroke.

SPEED 80
ACCEL 60
BESIDE = PICK + XY(0, -110, -38, 0)   ' 110 mm beside the part, 40 mm above the table

GO BESIDE
'GO PICK                     ' the collision: sideways and low, through the feeder's side
JUMP PICK LIMZ AUTO          ' the fix: up just enough, across, down onto the part
DELAY 0.2                    ' close the gripper
PAYLOAD 0.4, 0.0002

LIMZ AUTO                    ' from here on every JUMP finds its own height
JUMP PALLET_FIRST            ' over the feeder's edge and the pallet, carrying the part
DELAY 0.2
PAYLOAD 0
JUMP BESIDE
HOME
