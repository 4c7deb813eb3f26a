# ptet_bench: ptet against VTK's vtkUnstructuredGridQuadricDecimation and zlib VTU files, in one
# run (bench/RESULTS.md). The simplifier and archive sides are compiled in when their libraries
# exist in this build.
add_executable(ptet_bench
  bench_main.cpp   # the harness: runs, figures, table, JSON, CSV, SVG
  measure.cpp      # wall time; peak memory of each method in a forked child
  vtk_side.cpp     # the baseline: VTK's decimator, writer and reader
)
target_link_libraries(ptet_bench PRIVATE ptet_quality ptet_converters CLI11::CLI11 ${VTK_LIBRARIES})
if(TARGET ptet_simplify)
  target_link_libraries(ptet_bench PRIVATE ptet_simplify ptet_progressive)
  target_compile_definitions(ptet_bench PRIVATE PTET_BENCH_HAVE_SIMPLIFY)
endif()
if(TARGET ptet_format)
  target_link_libraries(ptet_bench PRIVATE ptet_format)
  target_compile_definitions(ptet_bench PRIVATE PTET_BENCH_HAVE_ARCHIVE)
endif()
vtk_module_autoinit(TARGETS ptet_bench MODULES ${VTK_LIBRARIES})

# ptet_traversal_probe: bytes and decoding time of a face-traversal code of a level's tets
# (bench/RESULTS.md, the budget both goals would share).
if(TARGET ptet_format)
  add_executable(ptet_traversal_probe traversal_probe.cpp)
  target_link_libraries(ptet_traversal_probe PRIVATE ptet_format ptet_codec)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    target_compile_options(ptet_traversal_probe PRIVATE -mpopcnt)  # the free-id set counts bits
  endif()
endif()

# ptet_prefix_probe: bytes and decoding time of a code of the finest level in the archive's order
# whose decoder keeps per-vertex neighbour lists instead of the incidence (bench/RESULTS.md).
if(TARGET ptet_format)
  add_executable(ptet_prefix_probe prefix_probe.cpp)
  target_link_libraries(ptet_prefix_probe PRIVATE ptet_format ptet_codec ptet_simplify)
endif()

# ptet_extract_timer: open + extract of some levels of an existing archive, timed (the reader
# alone, without ptet_bench's simplification and VTK runs).
if(TARGET ptet_format)
  add_executable(ptet_extract_timer extract_timer.cpp)
  target_link_libraries(ptet_extract_timer PRIVATE ptet_format)
endif()
