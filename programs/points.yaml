# scara-tui points: x, y, z in mm, roll in degrees, hand right|left
format: scara-points/1
points:
  P1: {x: 300.0, y: 150.0, z: 220.0, roll: 0.0, hand: right, note: "demo: start, above the table"}
  P2: {x: 450.0, y: 150.0, z: 220.0, roll: 0.0, hand: right, note: "demo"}
  P3: {x: 500.0, y: -50.0, z: 200.0, roll: 30.0, hand: right, note: "demo"}
  P4: {x: 400.0, y: -150.0, z: 180.0, roll: 45.0, hand: right, note: "demo"}
  P5: {x: 280.0, y: -60.0, z: 200.0, roll: 0.0, hand: right, note: "demo"}
  pick: {x: 350.0, y: 300.0, z: 178.0, roll: 0.0, hand: right, note: "part on the feeder (top at 180 mm)"}
  pallet_first: {x: 346.667, y: -196.667, z: 142.0, roll: 0.0, hand: right, note: "pallet pocket row 1, column 1"}
  pallet_row_end: {x: 453.333, y: -196.667, z: 142.0, roll: 0.0, hand: right, note: "pallet pocket row 1, column 3"}
  pallet_col_end: {x: 346.667, y: -303.333, z: 142.0, roll: 0.0, hand: right, note: "pallet pocket row 3, column 1"}
  contour_centre: {x: 420.0, y: 40.0, z: 150.0, roll: 0.0, hand: right, note: "centre of the contour on the table"}
