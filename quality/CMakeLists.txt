# Quality figures of a simplified mesh against its original (ptet stats, bench/), and the
# SVG plots of those figures.
find_package(Threads REQUIRED)
add_library(ptet_quality STATIC
  spatial_grid.cpp
  locate.cpp
  compare.cpp
  svg_plot.cpp
)
target_link_libraries(ptet_quality PUBLIC ptet_mesh PRIVATE Threads::Threads)
