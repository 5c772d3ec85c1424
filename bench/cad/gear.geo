// (i) Gear-like disc: a 10 mm thick disc (root radius 27.5 mm) with 10 trapezoidal teeth to radius 34, a 16 mm
// bore and a 4 x 3 mm keyway. Stood on its edge (rotated 60 degrees about x) and moved to (0, -120, 80).
SetFactory("OpenCASCADE");
nt = 10; t = 10;
Cylinder(1) = {0, 0, 0, 0, 0, t, 27.5};
For k In {0:nt - 1}
  a = 2 * Pi * k / nt;
  // a tooth in its own frame: root half-width 4 at r = 27 (inside the disc), tip half-width 2 at r = 34
  p1 = newp; Point(p1) = {27 * Cos(a) - 4 * Sin(a), 27 * Sin(a) + 4 * Cos(a), 0};
  p2 = newp; Point(p2) = {34 * Cos(a) - 2 * Sin(a), 34 * Sin(a) + 2 * Cos(a), 0};
  p3 = newp; Point(p3) = {34 * Cos(a) + 2 * Sin(a), 34 * Sin(a) - 2 * Cos(a), 0};
  p4 = newp; Point(p4) = {27 * Cos(a) + 4 * Sin(a), 27 * Sin(a) - 4 * Cos(a), 0};
  l1 = newl; Line(l1) = {p1, p2};
  l2 = newl; Line(l2) = {p2, p3};
  l3 = newl; Line(l3) = {p3, p4};
  l4 = newl; Line(l4) = {p4, p1};
  cl = newll; Curve Loop(cl) = {l1, l2, l3, l4};
  s = news; Plane Surface(s) = {cl};
  ex[] = Extrude {0, 0, t} { Surface{s}; };
  teeth(k) = ex[1];
EndFor
BooleanUnion(100) = { Volume{1}; Delete; }{ Volume{teeth()}; Delete; };
Cylinder(101) = {0, 0, -1, 0, 0, t + 2, 8};
Box(102) = {-2, 6, -1, 4, 5, t + 2};
BooleanUnion(103) = { Volume{101}; Delete; }{ Volume{102}; Delete; };
BooleanDifference(104) = { Volume{100}; Delete; }{ Volume{103}; Delete; };
eps = 1e-3;
front() = Surface In BoundingBox{-35, -35, t - eps, 35, 35, t + eps};
back() = Surface In BoundingBox{-35, -35, -eps, 35, 35, eps};
bore() = Surface In BoundingBox{-8 - eps, -8 - eps, -eps, 8 + eps, 8 + eps, t + eps};
keyway() = Surface In BoundingBox{-2 - eps, 6 - eps, -eps, 2 + eps, 11 + eps, t + eps};
teeth() = Abs(Boundary{ Volume{104}; });
teeth() -= {front(), back(), bore(), keyway()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{104}; });
Rotate {{1, 0, 0}, {0, 0, 0}, Pi / 3} { Volume{104}; }
Translate {0, -120, 80} { Volume{104}; }
new() = Abs(Boundary{ Volume{104}; });
Include "remap.inc";

grp() = front();
Call Remap;
Physical Surface("front") = grp();
grp() = back();
Call Remap;
Physical Surface("back") = grp();
grp() = bore();
Call Remap;
Physical Surface("bore") = grp();
grp() = keyway();
Call Remap;
Physical Surface("keyway") = grp();
grp() = teeth();
Call Remap;
Physical Surface("teeth") = grp();
Physical Volume("gear") = {104};
