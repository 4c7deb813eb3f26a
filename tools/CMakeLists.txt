add_executable(ptet
  main.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_check.cpp
  cmd_formats.cpp
  cmd_stats.cpp
  cmd_extract.cpp
  cmd_verify.cpp
  archive_info.cpp
  cmd_simplify.cpp
  info_plot.cpp
  option_checks.cpp
)
target_link_libraries(ptet PRIVATE ptet_mesh ptet_converters CLI11::CLI11)
target_link_libraries(ptet PRIVATE ptet_quality)  # ptet stats
target_link_libraries(ptet PRIVATE ptet_simplify)  # ptet simplify
target_link_libraries(ptet PRIVATE ptet_format)  # ptet extract, verify, info on archives
vtk_module_autoinit(TARGETS ptet MODULES ${VTK_LIBRARIES})

add_subdirectory(fuzz)  # fuzz targets: a library for the corpus test, libFuzzer binaries with PTET_FUZZ
