// (b) Flange: a 100 mm disc, 12 mm thick, with a 44 mm hub 28 mm high, the hub's root filleted (R 4), a 24 mm
// bore through both and a bolt circle of six 10 mm holes on a 72 mm circle. Tilted (20 degrees about x, 35
// about y) and moved to (-30, 60, 10), as a flange on an inclined pipe.
SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 12, 50};
Cylinder(2) = {0, 0, 12, 0, 0, 28, 22};
BooleanUnion(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
root() = Curve In BoundingBox{-22.1, -22.1, 11.9, 22.1, 22.1, 12.1};
f() = Fillet{3}{root()}{4};
Cylinder(10) = {0, 0, -1, 0, 0, 42, 12};
For k In {0:5}
  Cylinder(11 + k) = {36 * Cos(k * Pi / 3), 36 * Sin(k * Pi / 3), -1, 0, 0, 14, 5};
EndFor
BooleanDifference(20) = { Volume{f(0)}; Delete; }{ Volume{10:16}; Delete; };

eps = 1e-3;
all() = Abs(Boundary{ Volume{20}; });
bore() = Surface In BoundingBox{-12-eps, -12-eps, -eps, 12+eps, 12+eps, 40+eps};
bolts() = Surface In BoundingBox{-41-eps, -41-eps, -eps, 41+eps, 41+eps, 12+eps};
disc_bottom() = Surface In BoundingBox{-50-eps, -50-eps, -eps, 50+eps, 50+eps, eps};
disc_top() = Surface In BoundingBox{-50-eps, -50-eps, 12-eps, 50+eps, 50+eps, 12+eps};
bolts() -= {bore(), disc_bottom(), disc_top()};
hub_top() = Surface In BoundingBox{-22-eps, -22-eps, 40-eps, 22+eps, 22+eps, 40+eps};
hub() = Surface In BoundingBox{-22-eps, -22-eps, 16-eps, 22+eps, 22+eps, 40+eps};
hub() -= {bore(), hub_top()};
fillet() = Surface In BoundingBox{-29, -29, 11, 29, 29, 19};  // OCC boxes of toroidal faces are loose
fillet() -= {hub(), disc_top(), bore()};
rim() = all();
rim() -= {bore(), bolts(), disc_bottom(), disc_top(), hub_top(), hub(), fillet()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{20}; });
Rotate {{1, 0, 0}, {0, 0, 0}, 20 * Pi / 180} { Volume{20}; }
Rotate {{0, 1, 0}, {0, 0, 0}, 35 * Pi / 180} { Volume{20}; }
Translate {-30, 60, 10} { Volume{20}; }
new() = Abs(Boundary{ Volume{20}; });
Include "remap.inc";

grp() = bore();
Call Remap;
Physical Surface("bore") = grp();
grp() = bolts();
Call Remap;
Physical Surface("bolt_holes") = grp();
grp() = disc_bottom();
Call Remap;
Physical Surface("disc_bottom") = grp();
grp() = disc_top();
Call Remap;
Physical Surface("disc_top") = grp();
grp() = rim();
Call Remap;
Physical Surface("rim") = grp();
grp() = hub();
Call Remap;
Physical Surface("hub") = grp();
grp() = hub_top();
Call Remap;
Physical Surface("hub_top") = grp();
grp() = fillet();
Call Remap;
Physical Surface("hub_fillet") = grp();
Physical Volume("flange") = {20};
