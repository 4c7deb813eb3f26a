add_library(ptet_simplify STATIC
  simplify.cpp            # the heap and the collapse loop (Staadt & Gross 1998)
  refusal.cpp             # why a collapse was refused
  vertex_kinds.cpp        # static tests: Table 1 as a permission table
  working_mesh.cpp        # the mutable mesh: incidence, boundary, creases
  edge_neighbourhood.cpp  # what a candidate collapse touches, gathered once
  costs.cpp               # eq. 4-7, normalised
  field_quadrics.cpp      # field error quadrics (Garland & Heckbert 1997, over the volume)
  link_condition.cpp      # Dey et al. 1999, boundary coned to a virtual vertex
  collapse_checks.cpp     # orientation, volume, boundary flips and self-intersections
  boundary_grid.cpp       # dynamic hashed grid over boundary triangles
  spatial_order.cpp       # Morton renumbering for memory locality
  split_layers.cpp        # layers of independent collapses, for batched vsplits
)
find_package(Threads REQUIRED)
target_link_libraries(ptet_simplify PUBLIC ptet_progressive PRIVATE ptet_build_flags Threads::Threads)
