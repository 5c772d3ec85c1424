// (j) Ribbed angle bracket: a 60 x 40 x 6 mm base and a 50 mm high, 6 mm thick upright stiffened by a thin
// (2 mm) triangular rib in the middle, two 7 mm holes in the base. The rib is thinner than the target edge
// and meets the plates in re-entrant edges. Rotated -20 degrees about y and moved to (-50, -60, -30).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 60, 40, 6};
Box(2) = {0, 0, 0, 6, 40, 50};
// the rib: a right triangle in the xz plane (legs 40 along the base, 40 up the upright), 2 mm thick in y
Point(101) = {6, 19, 6}; Point(102) = {46, 19, 6}; Point(103) = {6, 19, 46};
Line(101) = {101, 102}; Line(102) = {102, 103}; Line(103) = {103, 101};
Curve Loop(101) = {101, 102, 103};
Plane Surface(101) = {101};
rib[] = Extrude {0, 2, 0} { Surface{101}; };
BooleanUnion(10) = { Volume{1}; Delete; }{ Volume{2, rib[1]}; Delete; };
Cylinder(11) = {35, 9, -1, 0, 0, 8, 3.5};
Cylinder(12) = {35, 31, -1, 0, 0, 8, 3.5};
BooleanDifference(20) = { Volume{10}; Delete; }{ Volume{11, 12}; Delete; };
eps = 1e-3;
rib() = Surface In BoundingBox{6 - eps, 19 - eps, 6 - eps, 46 + eps, 21 + eps, 46 + eps};
holes() = Surface In BoundingBox{31.5 - eps, 5.5 - eps, -eps, 38.5 + eps, 34.5 + eps, 6 + eps};
holes() -= Surface In BoundingBox{-eps, -eps, 6 - eps, 60 + eps, 40 + eps, 6 + eps};
holes() -= Surface In BoundingBox{-eps, -eps, -eps, 60 + eps, 40 + eps, eps};
inside() = Surface In BoundingBox{6 - eps, -eps, 6 - eps, 60 + eps, 40 + eps, 50 + eps};  // the faces the rib stands on
inside() -= {rib(), holes()};
outside() = Abs(Boundary{ Volume{20}; });
outside() -= {rib(), holes(), inside()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{20}; });
Rotate {{0, 1, 0}, {0, 0, 0}, -20 * Pi / 180} { Volume{20}; }
Translate {-50, -60, -30} { Volume{20}; }
new() = Abs(Boundary{ Volume{20}; });
Include "remap.inc";

grp() = rib();
Call Remap;
Physical Surface("rib") = grp();
grp() = holes();
Call Remap;
Physical Surface("holes") = grp();
grp() = inside();
Call Remap;
Physical Surface("inside") = grp();
grp() = outside();
Call Remap;
Physical Surface("outside") = grp();
Physical Volume("bracket") = {20};
