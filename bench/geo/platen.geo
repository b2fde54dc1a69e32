// A platen-like mechanical part for the thesis's chapter 6 cases: a thick
// plate with four bolt holes, a central bore and a raised boss.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 100, 60, 12};
Cylinder(2) = {50, 30, 12, 0, 0, 8, 14};
BooleanUnion(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Cylinder(4) = {12, 12, -1, 0, 0, 30, 4};
Cylinder(5) = {88, 12, -1, 0, 0, 30, 4};
Cylinder(6) = {12, 48, -1, 0, 0, 30, 4};
Cylinder(7) = {88, 48, -1, 0, 0, 30, 4};
Cylinder(8) = {50, 30, -1, 0, 0, 30, 7};
BooleanDifference(9) = { Volume{3}; Delete; }{ Volume{4,5,6,7,8}; Delete; };
lc = DefineNumber[6, Name "lc"];
Mesh.CharacteristicLengthMax = lc;
Mesh.MinimumCirclePoints = 8;
Mesh.CharacteristicLengthExtendFromBoundary = 0;
