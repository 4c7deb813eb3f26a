// The blade of ../shared/bench/blade.geo with its two holes filled: three regions, the slab
// (physical volume 1) and the two plugs (2 and 3), meshed as one conforming mesh. The plugs'
// walls are interfaces that meet the slab's top and bottom faces in circles.
// gmsh -3 blade_regions.geo -setnumber lc 0.05 -o blade_regions.msh
SetFactory("OpenCASCADE");
DefineConstant[ lc = 0.05 ];
Box(1) = {0,0,0, 4,2,1};
Cylinder(2) = {1,1,0, 0,0,1, 0.4};
Cylinder(3) = {3,1,0, 0,0,1, 0.4};
BooleanFragments{ Volume{1}; Delete; }{ Volume{2,3}; Delete; }
Physical Volume("slab", 1) = {4};
Physical Volume("left plug", 2) = {2};
Physical Volume("right plug", 3) = {3};
Mesh.CharacteristicLengthMax = lc;
