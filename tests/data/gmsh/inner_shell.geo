// The unit box around an inner box [0.3, 0.7]^3, both volumes in one physical volume: the mesh
// is one region and the inner box's faces are a tagged surface inside the domain that cuts it
// in two (tests/data/gmsh/README.md).
// gmsh -3 inner_shell.geo -setnumber lc 0.1 -format msh41 -bin -o inner_shell.msh (the test's;
// bench/run_inner_surfaces.sh meshes it finer).
DefineConstant[ lc = 0.1 ];
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {0.3, 0.3, 0.3, 0.4, 0.4, 0.4};
v() = BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; };
shell() = Surface In BoundingBox{0.29, 0.29, 0.29, 0.71, 0.71, 0.71};
walls() = Surface{:};
walls() -= shell();
Physical Surface("walls", 11) = walls();
Physical Surface("shell", 12) = shell();
Physical Volume("fluid", 7) = {v()};
Mesh.CharacteristicLengthMax = lc;
