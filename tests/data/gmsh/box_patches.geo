// The unit box, its faces in three named physical surfaces and its volume in one (tests/data/gmsh/README.md).
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Physical Surface("inlet", 11) = {1};
Physical Surface("outlet", 12) = {2};
Physical Surface("walls", 13) = {3, 4, 5, 6};
Physical Volume("fluid", 7) = {1};
Mesh.CharacteristicLengthMax = 0.25;
