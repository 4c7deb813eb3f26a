add_library(ptet_progressive STATIC
  progressive.cpp
)
target_link_libraries(ptet_progressive PUBLIC ptet_mesh)
