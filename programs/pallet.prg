' pallet.prg - palletising: fill a 3 x 3 pallet from the feeder. The places are computed
' from a corner point and the pitches in two nested loops; the PALLET statement does the
' same from three taught corners (see the last loop).

SPEED 90
ACCEL 70
LIMZ 260
PITCH_X = 53.333            ' mm between columns
PITCH_Y = -53.333           ' mm between rows (rows go towards -y)
CORNER = PALLET_FIRST       ' the first pocket (row 1, column 1)

GO PICK + Z(60)
N = 0
FOR ROW = 0 TO 2
  FOR COL = 0 TO 2
    N = N + 1
    JUMP PICK
    PAYLOAD 0.3
    JUMP CORNER + XY(COL * PITCH_X, ROW * PITCH_Y, 0, 0)
    PAYLOAD 0
  NEXT COL
NEXT ROW
PRINT N, " parts placed"
DISPLAY

' Empty the pallet again, in reverse order, with the PALLET statement.
PALLET 1, PALLET_FIRST, PALLET_ROW_END, PALLET_COL_END, 3, 3
FOR I = 9 TO 1 STEP -1
  JUMP PALLET(1, I)
  PAYLOAD 0.3
  JUMP PICK
  PAYLOAD 0
NEXT I
HOME
DISPLAY
