// (c) Thin plate: a 120 x 60 mm sheet-metal plate only 1.5 mm thick (well under the ~4-6 mm target edge of a
// 3,000-vertex mesh), its corners rounded (R 6), with a 40 x 8 mm rounded slot and four 6 mm mounting holes.
// Tilted 15 degrees about y and moved to (10, 20, -5).
SetFactory("OpenCASCADE");
t = 1.5;
Box(1) = {0, 0, 0, 120, 60, t};
corners() = Curve In BoundingBox{-0.1, -0.1, -0.1, 0.1, 0.1, t + 0.1};
corners() += Curve In BoundingBox{119.9, -0.1, -0.1, 120.1, 0.1, t + 0.1};
corners() += Curve In BoundingBox{-0.1, 59.9, -0.1, 0.1, 60.1, t + 0.1};
corners() += Curve In BoundingBox{119.9, 59.9, -0.1, 120.1, 60.1, t + 0.1};
f() = Fillet{1}{corners()}{6};
// the slot: a box with two half-discs, centred at (60, 30)
Box(10) = {44, 26, -1, 32, 8, t + 2};
Cylinder(11) = {44, 30, -1, 0, 0, t + 2, 4};
Cylinder(12) = {76, 30, -1, 0, 0, t + 2, 4};
Cylinder(13) = {10, 10, -1, 0, 0, t + 2, 3};
Cylinder(14) = {110, 10, -1, 0, 0, t + 2, 3};
Cylinder(15) = {10, 50, -1, 0, 0, t + 2, 3};
Cylinder(16) = {110, 50, -1, 0, 0, t + 2, 3};
BooleanUnion(17) = { Volume{10}; Delete; }{ Volume{11, 12}; Delete; };
BooleanDifference(20) = { Volume{f(0)}; Delete; }{ Volume{17, 13:16}; Delete; };

eps = 1e-3;
all() = Abs(Boundary{ Volume{20}; });
top() = Surface In BoundingBox{-eps, -eps, t - eps, 120 + eps, 60 + eps, t + eps};
bottom() = Surface In BoundingBox{-eps, -eps, -eps, 120 + eps, 60 + eps, eps};
slot() = Surface In BoundingBox{40 - eps, 26 - eps, -eps, 80 + eps, 34 + eps, t + eps};
holes() = Surface In BoundingBox{7 - eps, 7 - eps, -eps, 13 + eps, 13 + eps, t + eps};
holes() += Surface In BoundingBox{107 - eps, 7 - eps, -eps, 113 + eps, 13 + eps, t + eps};
holes() += Surface In BoundingBox{7 - eps, 47 - eps, -eps, 13 + eps, 53 + eps, t + eps};
holes() += Surface In BoundingBox{107 - eps, 47 - eps, -eps, 113 + eps, 53 + eps, t + eps};
edge() = all();
edge() -= {top(), bottom(), slot(), holes()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{20}; });
Rotate {{0, 1, 0}, {0, 0, 0}, 15 * Pi / 180} { Volume{20}; }
Translate {10, 20, -5} { Volume{20}; }
new() = Abs(Boundary{ Volume{20}; });
Include "remap.inc";

grp() = top();
Call Remap;
Physical Surface("top") = grp();
grp() = bottom();
Call Remap;
Physical Surface("bottom") = grp();
grp() = slot();
Call Remap;
Physical Surface("slot") = grp();
grp() = holes();
Call Remap;
Physical Surface("mounting_holes") = grp();
grp() = edge();
Call Remap;
Physical Surface("edge") = grp();
Physical Volume("plate") = {20};
