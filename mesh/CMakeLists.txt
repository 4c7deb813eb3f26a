add_library(ptet_mesh STATIC
  tet_mesh.cpp
  region_tags.cpp
  topology.cpp
  geometry.cpp
  predicates.cpp
  surface_intersections.cpp
  validity.cpp
  unit_cube.cpp
  level_triangles.cpp
)
target_link_libraries(ptet_mesh PUBLIC ptet_common PRIVATE CGAL::CGAL)
