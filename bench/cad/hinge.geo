// A hinge bracket (written in review, not tuned on): a base plate with a slot, an upright with a bore, and a
// stiffening wedge -- which Gmsh's Wedge tapers along y, not z: a blade 2.4 thick at the upright, its two faces
// meeting at 4.6 degrees in a 25-long knife edge at x = 36 that hangs over the slot -- placed 500 mm from the
// origin and turned about an oblique axis. (hot refused it until session 16: the blade's edge went unsampled and
// its tip lost every tetrahedron.)
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 60, 40, 5};
Box(2) = {0, 0, 0, 6, 40, 35};
BooleanUnion(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Box(4) = {20, 15, -1, 25, 10, 7};           // the slot's middle
Cylinder(5) = {20, 20, -1, 0, 0, 7, 5};     // its rounded ends
Cylinder(6) = {45, 20, -1, 0, 0, 7, 5};
Cylinder(7) = {-1, 20, 24, 8, 0, 0, 7};     // the bore through the upright
BooleanDifference(8) = { Volume{3}; Delete; }{ Volume{4, 5, 6, 7}; Delete; };
Wedge(9) = {6, 18.8, 5, 30, 2.4, 25};       // the web: 2.4 thick, 30 along the plate, 25 up the upright
BooleanUnion(10) = { Volume{8}; Delete; }{ Volume{9}; Delete; };
Translate {500, 300, 200} { Volume{:}; }
Rotate {{2, -1, 3}, {500, 300, 200}, 0.7} { Volume{:}; }
Physical Volume("bracket") = {10};
Physical Surface("all") = Surface{:};
