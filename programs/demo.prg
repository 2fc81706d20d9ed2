' demo.prg - the seed paper's demonstration (section 6.2): MOVE the end effector through
' taught points with the dynamic simulation, then DISPLAY the 3D animation of the motion.
' Points P1..P5 are in points.yaml (taught on the TEACH screen). Run it headless with
'   scara-tui run programs/demo.prg

SPEED 60                    ' point-to-point moves at 60 % of the joints' limits
SPEEDS 200                  ' straight lines at 200 mm/s
ACCELS 1000                 ' ... accelerating at 1000 mm/s^2

GO P1                       ' joint-interpolated move to the start
MOVE P2, P3, P4, P5         ' one straight-line path through the via points, parabolic blends
DISPLAY                     ' show the animation of the motion so far

MOVE P5 + Z(40)             ' 40 mm straight up from P5
MOVE P1 + Z(20)
DELAY 0.5
HOME
DISPLAY
