add_executable(ptet
  main.cpp
)
target_link_libraries(ptet PRIVATE ptet_mesh CLI11::CLI11)
