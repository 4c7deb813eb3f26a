// The blade of ../shared/bench/blade.geo with boundary patches, as a CFD case tags them: inlet
// (x = 0), outlet (x = 4), the two hole walls, the other walls, and the top face in two halves
// that meet along x = 2 on a flat face. The slab is built as two halves fragmented into one
// conforming mesh (both in one physical volume, so the plane between them is no interface).
// gmsh -3 blade_patches.geo -setnumber lc 0.05 -o blade_patches.msh
SetFactory("OpenCASCADE");
DefineConstant[ lc = 0.05 ];
Box(1) = {0,0,0, 2,2,1};
Box(2) = {2,0,0, 2,2,1};
Cylinder(3) = {1,1,-0.1, 0,0,1.2, 0.4};
Cylinder(4) = {3,1,-0.1, 0,0,1.2, 0.4};
BooleanDifference(5) = { Volume{1}; Delete; }{ Volume{3}; Delete; };
BooleanDifference(6) = { Volume{2}; Delete; }{ Volume{4}; Delete; };
BooleanFragments{ Volume{5, 6}; Delete; }{}
e = 1e-6;
Physical Volume("slab", 1) = Volume{:};
Physical Surface("inlet", 11) = Surface In BoundingBox{-e, -e, -e, e, 2 + e, 1 + e};
Physical Surface("outlet", 12) = Surface In BoundingBox{4 - e, -e, -e, 4 + e, 2 + e, 1 + e};
Physical Surface("top left", 13) = Surface In BoundingBox{-e, -e, 1 - e, 2 + e, 2 + e, 1 + e};
Physical Surface("top right", 14) = Surface In BoundingBox{2 - e, -e, 1 - e, 4 + e, 2 + e, 1 + e};
Physical Surface("holes", 15) = Surface In BoundingBox{0.5, 0.5, -e, 3.5, 1.5, 1 + e};
Physical Surface("walls", 16) = {Surface In BoundingBox{-e, -e, -e, 4 + e, 2 + e, e},
                                 Surface In BoundingBox{-e, -e, -e, 4 + e, e, 1 + e},
                                 Surface In BoundingBox{-e, 2 - e, -e, 4 + e, 2 + e, 1 + e}};
Mesh.CharacteristicLengthMax = lc;
