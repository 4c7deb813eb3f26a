// Two boxes sharing the face x = 1, meshed as one conforming mesh: the left box is physical
// volume 7 ("solid"), the right one physical volume 9 ("fluid").
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 1, 1, 1};
BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; }
Physical Volume("solid", 7) = {1};
Physical Volume("fluid", 9) = {2};
Mesh.MeshSizeFactor = 4;
