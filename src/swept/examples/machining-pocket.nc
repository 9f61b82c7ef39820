%
O0001 (machining-pocket: a 40 x 30 x 3 mm pocket, 6 mm flat end mill)
(stock top at Z0; the tool point is the tip centre)
G21 G90 G17 G40 G49 G80
T1 M6
S12000 M3
G0 Z10
G0 X0 Y0
G0 Z1
(helical entry: one turn of radius 2 down to Z-1, then two more to Z-3)
G1 X2 Y0 F300
G3 X2 Y0 Z-1 I-2 J0
G3 X2 Y0 Z-2 I-2 J0
G3 X2 Y0 Z-3 I-2 J0
(zig-zag clearing, 4 mm step-over)
G1 X-17 Y-10 F800
G1 X17
G1 Y-6
G1 X-17
G1 Y-2
G1 X17
G1 Y2
G1 X-17
G1 Y6
G1 X17
G1 Y10
G1 X-17
(finishing contour: tool-centre path with corner arcs of radius 2)
G1 X-15 Y12
G1 X15
G2 X17 Y10 I0 J-2
G1 Y-10
G2 X15 Y-12 I-2 J0
G1 X-15
G2 X-17 Y-10 I0 J2
G1 Y10
G2 X-15 Y12 I2 J0
G0 Z10
M5
M30
%
