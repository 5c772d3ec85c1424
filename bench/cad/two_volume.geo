// (h) Two-volume fragment: a 60 x 40 x 15 mm base with a 24 mm cylindrical boss 20 mm high standing on it, as
// two solids of different materials sharing the boss's bottom disc (BooleanFragments: one interface face,
// meshed once, conforming on both sides). Two Physical Volumes, "base" and "boss". Rotated 10 degrees about z
// and moved to (30, -70, 5).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 60, 40, 15};
Cylinder(2) = {30, 20, 15, 0, 0, 20, 12};
BooleanFragments{ Volume{1, 2}; Delete; }{}
eps = 1e-3;
base = Volume In BoundingBox{-eps, -eps, -eps, 60 + eps, 40 + eps, 15 + eps};
boss = Volume In BoundingBox{18 - eps, 8 - eps, 15 - eps, 42 + eps, 32 + eps, 35 + eps};
interface() = Surface In BoundingBox{18 - eps, 8 - eps, 15 - eps, 42 + eps, 32 + eps, 15 + eps};
base_top() = Surface In BoundingBox{-eps, -eps, 15 - eps, 60 + eps, 40 + eps, 15 + eps};
base_top() -= interface();
base_bottom() = Surface In BoundingBox{-eps, -eps, -eps, 60 + eps, 40 + eps, eps};
base_sides() = Abs(Boundary{ Volume{base}; });
base_sides() -= {interface(), base_top(), base_bottom()};
boss_top() = Surface In BoundingBox{18 - eps, 8 - eps, 35 - eps, 42 + eps, 32 + eps, 35 + eps};
boss_side() = Abs(Boundary{ Volume{boss}; });
boss_side() -= {interface(), boss_top()};

// The placement renumbers the faces: remap the groups (remap.inc); the interface is in both lists.
old() = Abs(Boundary{ Volume{base}; });
old() += Abs(Boundary{ Volume{boss}; });
Rotate {{0, 0, 1}, {0, 0, 0}, 10 * Pi / 180} { Volume{base, boss}; }
Translate {30, -70, 5} { Volume{base, boss}; }
new() = Abs(Boundary{ Volume{base}; });
new() += Abs(Boundary{ Volume{boss}; });
Include "remap.inc";

grp() = base_bottom();
Call Remap;
Physical Surface("base_bottom") = grp();
grp() = base_top();
Call Remap;
Physical Surface("base_top") = grp();
grp() = base_sides();
Call Remap;
Physical Surface("base_sides") = grp();
grp() = boss_side();
Call Remap;
Physical Surface("boss_side") = grp();
grp() = boss_top();
Call Remap;
Physical Surface("boss_top") = grp();
grp() = interface();
Call Remap;
Physical Surface("interface") = grp();
Physical Volume("base") = {base};
Physical Volume("boss") = {boss};
