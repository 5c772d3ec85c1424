// (f) The classic CSG part: a 40 mm cube intersected with a sphere of radius 27 mm (its corners cut off), minus
// three 22 mm bores along the three axes. Rotated 30 degrees about (1, 2, 3) and moved to (120, -40, 35).
SetFactory("OpenCASCADE");
Box(1) = {-20, -20, -20, 40, 40, 40};
Sphere(2) = {0, 0, 0, 27};
BooleanIntersection(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Cylinder(4) = {-30, 0, 0, 60, 0, 0, 11};
Cylinder(5) = {0, -30, 0, 0, 60, 0, 11};
Cylinder(6) = {0, 0, -30, 0, 0, 60, 11};
BooleanDifference(10) = { Volume{3}; Delete; }{ Volume{4:6}; Delete; };

eps = 1e-3;
flats() = {};
For k In {0:1}
  s = 40 * k - 20;
  flats() += Surface In BoundingBox{s - eps, -20 - eps, -20 - eps, s + eps, 20 + eps, 20 + eps};
  flats() += Surface In BoundingBox{-20 - eps, s - eps, -20 - eps, 20 + eps, s + eps, 20 + eps};
  flats() += Surface In BoundingBox{-20 - eps, -20 - eps, s - eps, 20 + eps, 20 + eps, s + eps};
EndFor
bore_x() = Surface In BoundingBox{-20 - eps, -11 - eps, -11 - eps, 20 + eps, 11 + eps, 11 + eps};
bore_y() = Surface In BoundingBox{-11 - eps, -20 - eps, -11 - eps, 11 + eps, 20 + eps, 11 + eps};
bore_z() = Surface In BoundingBox{-11 - eps, -11 - eps, -20 - eps, 11 + eps, 11 + eps, 20 + eps};
sphere() = Abs(Boundary{ Volume{10}; });
sphere() -= {flats(), bore_x(), bore_y(), bore_z()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{10}; });
Rotate {{1, 2, 3}, {0, 0, 0}, Pi / 6} { Volume{10}; }
Translate {120, -40, 35} { Volume{10}; }
new() = Abs(Boundary{ Volume{10}; });
Include "remap.inc";

grp() = flats();
Call Remap;
Physical Surface("cube_faces") = grp();
grp() = sphere();
Call Remap;
Physical Surface("sphere") = grp();
grp() = bore_x();
Call Remap;
Physical Surface("bore_x") = grp();
grp() = bore_y();
Call Remap;
Physical Surface("bore_y") = grp();
grp() = bore_z();
Call Remap;
Physical Surface("bore_z") = grp();
Physical Volume("csg") = {10};
