add_library(ptet_progressive STATIC
  progressive.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(ptet_progressive PUBLIC ptet_mesh PRIVATE Threads::Threads)
