// (d) Chamfered box: a 60 x 40 x 30 mm block whose four top edges carry a 1.5 mm chamfer, narrower than the
// ~5 mm target edge of a 3,000-vertex mesh (the chamfer faces meet the top and the sides at 135 degrees: two
// feature lines 2.1 mm apart). Rotated 40 degrees about (1, 1, 0) and moved to (200, 50, -20).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 60, 40, 30};
top_edges() = Curve In BoundingBox{-0.1, -0.1, 29.9, 60.1, 40.1, 30.1};
top() = Surface In BoundingBox{-0.1, -0.1, 29.9, 60.1, 40.1, 30.1};
v() = Chamfer{1}{top_edges()}{top(0), top(0), top(0), top(0)}{1.5};

eps = 1e-3;
all() = Abs(Boundary{ Volume{v(0)}; });
top() = Surface In BoundingBox{-eps, -eps, 30 - eps, 60 + eps, 40 + eps, 30 + eps};
bottom() = Surface In BoundingBox{-eps, -eps, -eps, 60 + eps, 40 + eps, eps};
sides() = Surface In BoundingBox{-eps, -eps, -eps, 60 + eps, 40 + eps, 28.5 + eps};
sides() -= bottom();
chamfers() = all();
chamfers() -= {top(), bottom(), sides()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{v(0)}; });
Rotate {{1, 1, 0}, {0, 0, 0}, 40 * Pi / 180} { Volume{v(0)}; }
Translate {200, 50, -20} { Volume{v(0)}; }
new() = Abs(Boundary{ Volume{v(0)}; });
Include "remap.inc";

grp() = top();
Call Remap;
Physical Surface("top") = grp();
grp() = bottom();
Call Remap;
Physical Surface("bottom") = grp();
grp() = sides();
Call Remap;
Physical Surface("sides") = grp();
grp() = chamfers();
Call Remap;
Physical Surface("chamfers") = grp();
Physical Volume("block") = {v(0)};
