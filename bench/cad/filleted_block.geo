// (g) Filleted solid: a 50 x 30 x 20 mm block with every edge rounded (R 4: 12 edge fillets meeting in 8
// corner blends) and a 12 mm through hole. Rotated 25 degrees about (0, 1, 1) and moved to (-80, 10, 45).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 50, 30, 20};
e() = Abs(Boundary{ Surface{ Abs(Boundary{ Volume{1}; }) }; });
e() = Unique(e());
f() = Fillet{1}{e()}{4};
Cylinder(2) = {25, 15, -1, 0, 0, 22, 6};
BooleanDifference(3) = { Volume{f(0)}; Delete; }{ Volume{2}; Delete; };

eps = 1e-3;
flats() = Surface In BoundingBox{-eps, -eps, -eps, 50 + eps, 30 + eps, eps};
flats() += Surface In BoundingBox{-eps, -eps, 20 - eps, 50 + eps, 30 + eps, 20 + eps};
flats() += Surface In BoundingBox{-eps, -eps, -eps, eps, 30 + eps, 20 + eps};
flats() += Surface In BoundingBox{50 - eps, -eps, -eps, 50 + eps, 30 + eps, 20 + eps};
flats() += Surface In BoundingBox{-eps, -eps, -eps, 50 + eps, eps, 20 + eps};
flats() += Surface In BoundingBox{-eps, 30 - eps, -eps, 50 + eps, 30 + eps, 20 + eps};
hole() = Surface In BoundingBox{19 - eps, 9 - eps, -eps, 31 + eps, 21 + eps, 20 + eps};
corners() = {};
For i In {0:1}
  For j In {0:1}
    For k In {0:1}
      corners() += Surface In BoundingBox{46 * i - 1, 26 * j - 1, 16 * k - 1, 46 * i + 5, 26 * j + 5, 16 * k + 5};
    EndFor
  EndFor
EndFor
fillets() = Abs(Boundary{ Volume{3}; });
fillets() -= {flats(), hole(), corners()};

// The placement renumbers the faces: remap the groups (remap.inc).
old() = Abs(Boundary{ Volume{3}; });
Rotate {{0, 1, 1}, {0, 0, 0}, 25 * Pi / 180} { Volume{3}; }
Translate {-80, 10, 45} { Volume{3}; }
new() = Abs(Boundary{ Volume{3}; });
Include "remap.inc";

grp() = flats();
Call Remap;
Physical Surface("flat_faces") = grp();
grp() = fillets();
Call Remap;
Physical Surface("edge_fillets") = grp();
grp() = corners();
Call Remap;
Physical Surface("corner_blends") = grp();
grp() = hole();
Call Remap;
Physical Surface("hole") = grp();
Physical Volume("block") = {3};
