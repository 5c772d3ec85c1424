// A pillow block (not one of the tuned parts): a base plate with two bolt holes, a boss with a bore, the base's
// two end edges chamfered (a 45-degree wedge cut, 2.5 wide); rotated about an oblique axis, as a part comes out
// of CAD.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 90, 36, 10};
Cylinder(2) = {45, 0, 28, 0, 36, 0, 20};
Box(3) = {25, 0, 0, 40, 36, 28};
BooleanUnion(4) = { Volume{1}; Delete; }{ Volume{2, 3}; Delete; };
Cylinder(5) = {45, -1, 28, 0, 38, 0, 11};
Cylinder(6) = {10, 18, -1, 0, 0, 12, 4.5};
Cylinder(7) = {80, 18, -1, 0, 0, 12, 4.5};
Box(9) = {-5, -1, 10 - 1.77, 10, 38, 10};
Rotate {{0, 1, 0}, {0, 0, 10}, Pi / 4} { Volume{9}; }
Box(10) = {85, -1, 10 - 1.77, 10, 38, 10};
Rotate {{0, 1, 0}, {90, 0, 10}, -Pi / 4} { Volume{10}; }
BooleanDifference(8) = { Volume{4}; Delete; }{ Volume{5, 6, 7, 9, 10}; Delete; };
Rotate {{1, 2, 3}, {0, 0, 0}, 0.6} { Volume{:}; }
