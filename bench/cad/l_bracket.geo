// (a) L-bracket: a 80 x 50 x 8 mm base plate and a 60 mm high, 8 mm thick upright, the inner corner filleted
// (R 6), the outer corner rounded (R 12), four 8.5 mm bolt holes in the base and two in the upright. Modelled
// at the origin, then placed as it sits in an assembly: rotated 30 degrees about z and moved to (120, -40, 35).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 80, 50, 8};
Box(2) = {0, 0, 0, 8, 50, 60};
BooleanUnion(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
inner() = Curve In BoundingBox{7.9, -0.1, 7.9, 8.1, 50.1, 8.1};
outer() = Curve In BoundingBox{-0.1, -0.1, -0.1, 0.1, 50.1, 0.1};
f() = Fillet{3}{inner(), outer()}{6, 12};
// bolt holes: 4 through the base (z), 2 through the upright (x)
Cylinder(10) = {30, 13, -1, 0, 0, 10, 4.25};
Cylinder(11) = {30, 37, -1, 0, 0, 10, 4.25};
Cylinder(12) = {65, 13, -1, 0, 0, 10, 4.25};
Cylinder(13) = {65, 37, -1, 0, 0, 10, 4.25};
Cylinder(14) = {-1, 15, 42, 10, 0, 0, 4.25};
Cylinder(15) = {-1, 35, 42, 10, 0, 0, 4.25};
BooleanDifference(20) = { Volume{f(0)}; Delete; }{ Volume{10:15}; Delete; };

eps = 1e-3;
base_holes() = Surface In BoundingBox{25.7-eps, 8.7-eps, -eps, 69.3+eps, 41.3+eps, 8+eps};
base_holes() -= Surface In BoundingBox{-eps, -eps, 8-eps, 80+eps, 50+eps, 8+eps};   // not the top face
base_holes() -= Surface In BoundingBox{-eps, -eps, -eps, 80+eps, 50+eps, eps};      // nor the bottom
upright_holes() = Surface In BoundingBox{-eps, 10.7-eps, 37.7-eps, 8+eps, 39.3+eps, 46.3+eps};
base_top() = Surface In BoundingBox{-eps, -eps, 8-eps, 80+eps, 50+eps, 8+eps};
bottom() = Surface In BoundingBox{-eps, -eps, -eps, 80+eps, 50+eps, eps};
end_face() = Surface In BoundingBox{80-eps, -eps, -eps, 80+eps, 50+eps, 8+eps};
upright_inner() = Surface In BoundingBox{8-eps, -eps, 8-eps, 8+eps, 50+eps, 60+eps};
upright_outer() = Surface In BoundingBox{-eps, -eps, -eps, eps, 50+eps, 60+eps};
top_edge() = Surface In BoundingBox{-eps, -eps, 60-eps, 8+eps, 50+eps, 60+eps};
sides() = Surface In BoundingBox{-eps, -eps, -eps, 80+eps, eps, 60+eps};
sides() += Surface In BoundingBox{-eps, 50-eps, -eps, 80+eps, 50+eps, 60+eps};
fillet_inner() = Surface In BoundingBox{8-eps, -eps, 8-eps, 14+eps, 50+eps, 14+eps};
fillet_inner() -= base_top();
fillet_inner() -= upright_inner();
fillet_outer() = Surface In BoundingBox{-eps, -eps, -eps, 12+eps, 50+eps, 12+eps};
fillet_outer() -= {bottom(), upright_outer(), fillet_inner(), base_top(), upright_inner(), sides()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{20}; });
Rotate {{0, 0, 1}, {0, 0, 0}, Pi / 6} { Volume{20}; }
Translate {120, -40, 35} { Volume{20}; }
new() = Abs(Boundary{ Volume{20}; });
Include "remap.inc";

grp() = base_holes();
Call Remap;
Physical Surface("bolt_holes_base") = grp();
grp() = upright_holes();
Call Remap;
Physical Surface("bolt_holes_upright") = grp();
grp() = base_top();
Call Remap;
Physical Surface("base_top") = grp();
grp() = bottom();
Call Remap;
Physical Surface("bottom") = grp();
grp() = end_face();
Call Remap;
Physical Surface("base_end") = grp();
grp() = upright_inner();
Call Remap;
Physical Surface("upright_inner") = grp();
grp() = upright_outer();
Call Remap;
Physical Surface("upright_outer") = grp();
grp() = top_edge();
Call Remap;
Physical Surface("upright_top") = grp();
grp() = sides();
Call Remap;
Physical Surface("sides") = grp();
grp() = fillet_inner();
Call Remap;
Physical Surface("fillet_inner") = grp();
grp() = fillet_outer();
Call Remap;
Physical Surface("fillet_outer") = grp();
Physical Volume("bracket") = {20};
