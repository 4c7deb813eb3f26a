# Fuzz targets (fuzz_targets.h): a library the corpus test links in every build, and with
# -DPTET_FUZZ=ON (clang) one libFuzzer binary per target plus the seed writer.
add_library(ptet_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(ptet_fuzz_targets PUBLIC ptet_build_flags ptet_converters ptet_simplify ptet_codec ptet_format)

if(PTET_FUZZ)
  add_executable(ptet_fuzz_seeds write_seeds.cpp)
  target_link_libraries(ptet_fuzz_seeds PRIVATE ptet_fuzz_targets)
  vtk_module_autoinit(TARGETS ptet_fuzz_seeds MODULES ${VTK_LIBRARIES})
  foreach(name tetgen off vtu vtk gmsh medit meshb vsplit_chunk checkpoint input_id_table archive)
    add_executable(fuzz_${name} fuzz_main.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE PTET_FUZZ_TARGET="${name}")
    target_link_libraries(fuzz_${name} PRIVATE ptet_fuzz_targets)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    vtk_module_autoinit(TARGETS fuzz_${name} MODULES ${VTK_LIBRARIES})
  endforeach()
endif()
