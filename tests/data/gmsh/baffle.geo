// The unit box with a baffle inside: a plate at x = 0.5 over y, z in [0.25, 0.75], embedded in the
// volume so that the mesh conforms to it (tests/data/gmsh/README.md).
// gmsh -3 baffle.geo -setnumber lc 0.1 -format msh41 -bin -o baffle.msh (the test's;
// bench/run_inner_surfaces.sh meshes it finer).
DefineConstant[ lc = 0.1 ];
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Rectangle(100) = {0.5, 0.25, 0.25, 0.5, 0.5};
Rotate {{0, 1, 0}, {0.5, 0.25, 0.25}, -Pi / 2} { Surface{100}; }
Surface{100} In Volume{1};
Physical Surface("walls", 11) = {1, 2, 3, 4, 5, 6};
Physical Surface("baffle", 12) = {100};
Physical Volume("fluid", 7) = {1};
Mesh.CharacteristicLengthMax = lc;
