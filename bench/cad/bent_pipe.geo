// (e) Bent thin-walled pipe: a 20 mm tube with a 1.5 mm wall swept along a path with two 90-degree bends in
// different planes (up 40 mm, bend R 30 towards +x, 40 mm, bend R 25 towards +y, 30 mm): the annulus
// extruded along the wire (an OpenCASCADE pipe, Extrude ... Using Wire). Moved to (50, 50, 0) and rotated
// 25 degrees about z.
SetFactory("OpenCASCADE");
Point(1) = {0, 0, 0}; Point(2) = {0, 0, 40}; Point(3) = {30, 0, 40}; Point(4) = {30, 0, 70};
Point(5) = {70, 0, 70}; Point(6) = {70, 25, 70}; Point(7) = {95, 25, 70}; Point(8) = {95, 55, 70};
Line(1) = {1, 2}; Circle(2) = {2, 3, 4}; Line(3) = {4, 5}; Circle(4) = {5, 6, 7}; Line(5) = {7, 8};
Wire(1) = {1:5};
Disk(1) = {0, 0, 0, 10};
Disk(2) = {0, 0, 0, 8.5};
BooleanDifference(3) = { Surface{1}; Delete; }{ Surface{2}; Delete; };
v[] = Extrude { Surface{3}; } Using Wire {1};
Recursive Delete { Curve{1:5}; Surface{3}; }   // the path and the profile (the pipe has copies of its own)

// The inner wall: the faces inside the inner tube's (radius 8.5) box along each of the 5 pieces of the path.
r = 8.5; eps = 1e-3;
inner() = Surface In BoundingBox{-r - eps, -r - eps, -eps, r + eps, r + eps, 40 + eps};
inner() += Surface In BoundingBox{-r - eps, -r - eps, 40 - eps, 30 + eps, r + eps, 70 + r + eps};
inner() += Surface In BoundingBox{30 - eps, -r - eps, 70 - r - eps, 70 + eps, r + eps, 70 + r + eps};
inner() += Surface In BoundingBox{70 - eps, -r - eps, 70 - r - eps, 95 + r + eps, 25 + eps, 70 + r + eps};
inner() += Surface In BoundingBox{95 - r - eps, 25 - eps, 70 - r - eps, 95 + r + eps, 55 + eps, 70 + r + eps};
inlet() = Surface In BoundingBox{-10 - eps, -10 - eps, -eps, 10 + eps, 10 + eps, eps};
outlet() = Surface In BoundingBox{85 - eps, 55 - eps, 60 - eps, 105 + eps, 55 + eps, 80 + eps};
inner() -= {inlet(), outlet()};
outer() = Abs(Boundary{ Volume{v[0]}; });
outer() -= {inner(), inlet(), outlet()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{v[0]}; });
Translate {50, 50, 0} { Volume{v[0]}; }
Rotate {{0, 0, 1}, {50, 50, 0}, 25 * Pi / 180} { Volume{v[0]}; }
new() = Abs(Boundary{ Volume{v[0]}; });
Include "remap.inc";

grp() = outer();
Call Remap;
Physical Surface("outer_wall") = grp();
grp() = inner();
Call Remap;
Physical Surface("inner_wall") = grp();
grp() = inlet();
Call Remap;
Physical Surface("inlet") = grp();
grp() = outlet();
Call Remap;
Physical Surface("outlet") = grp();
Physical Volume("pipe") = {v[0]};
