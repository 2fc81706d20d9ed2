' contour.prg - follow a closed straight-line contour with blended corners: a hexagon around
' a taught centre, at constant speed, with continuous-path mode blending consecutive MOVEs.

RADIUS = 70                 ' mm from the centre to each corner
SPEEDS 150
ACCELS 800

START = CONTOUR_CENTRE + XY(RADIUS, 0, 0, 0)
GO START + Z(50)
MOVE START                  ' straight down onto the contour
CP ON                       ' blend the MOVEs below into one path: no stop at the corners
FOR K = 1 TO 6
  MOVE CONTOUR_CENTRE + XY(RADIUS * COS(60 * K), RADIUS * SIN(60 * K), 0, 0)
NEXT K
CP OFF                      ' the path stops back at START
DISPLAY

' The same contour in one statement, through the via points, 20 mm higher:
UP = Z(20)
MOVE START + UP, CONTOUR_CENTRE + UP + XY(RADIUS * COS(60), RADIUS * SIN(60), 0, 0), CONTOUR_CENTRE + UP + XY(RADIUS * COS(120), RADIUS * SIN(120), 0, 0), CONTOUR_CENTRE + UP + XY(-RADIUS, 0, 0, 0), CONTOUR_CENTRE + UP + XY(RADIUS * COS(240), RADIUS * SIN(240), 0, 0), CONTOUR_CENTRE + UP + XY(RADIUS * COS(300), RADIUS * SIN(300), 0, 0), START + UP
HOME
