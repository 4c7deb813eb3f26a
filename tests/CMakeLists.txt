# The test suite: one executable per area, Catch2 v2, each test case registered with ctest.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(ptet_test_support STATIC
  support/test_main.cpp
  support/test_support.cpp
)
target_link_libraries(ptet_test_support PUBLIC Catch2::Catch2 ptet_mesh)
target_compile_definitions(ptet_test_support PUBLIC
  PTET_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PTET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PTET_EXECUTABLE="$<TARGET_FILE:ptet>")

# catch_discover_tests registers each test case under its name as a CMake list item: a ';' in a
# name would split it into names that match no test case, which then pass without running.
file(GLOB_RECURSE ptet_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${ptet_test_sources})
  file(STRINGS ${source} split_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(split_names)
    message(FATAL_ERROR "${source}: a test case name holds ';', which ctest would split: ${split_names}")
  endif()
endforeach()

function(ptet_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ptet_test_support ${ARG_LIBS})
  add_dependencies(${name} ptet)
  catch_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endfunction()

# --- mesh model ---------------------------------------------------------------
ptet_add_test(test_mesh
  SOURCES mesh/test_topology.cpp mesh/test_predicates.cpp mesh/test_validity.cpp mesh/test_level_triangles.cpp
  LIBS ptet_mesh CGAL::CGAL)

# --- progressive ----------------------------------------------------------------
ptet_add_test(test_progressive
  SOURCES progressive/test_progressive.cpp support/random_collapses.cpp
  LIBS ptet_progressive)

# --- quality figures (ptet stats) ---------------------------------------------------
ptet_add_test(test_quality
  SOURCES quality/test_quality.cpp quality/test_stats_cli.cpp
  LIBS ptet_quality)

# --- simplifier -------------------------------------------------------------------
ptet_add_test(test_simplify
  SOURCES simplify/level_checks.cpp simplify/test_levels.cpp simplify/test_replay.cpp simplify/test_table1.cpp
          simplify/test_refusals.cpp simplify/test_options.cpp simplify/test_field_quadrics.cpp
          simplify/test_packed_list.cpp simplify/test_link_condition.cpp simplify/test_quaternary_heap.cpp
          simplify/test_split_layers.cpp simplify/test_regions.cpp simplify/test_patches.cpp
  LIBS ptet_simplify ptet_converters ptet_quality)

# --- converters and the mesh commands of the CLI -----------------------------------------
ptet_add_test(test_converters
  SOURCES converters/converter_test_helpers.cpp converters/vtk_grids.cpp converters/test_round_trips.cpp converters/test_vtu.cpp
          converters/test_bad_input.cpp converters/test_interop.cpp converters/test_truncation.cpp
          converters/test_text_formats.cpp converters/test_vtk_legacy.cpp converters/test_gmsh.cpp converters/test_medit.cpp
  LIBS ptet_converters)
vtk_module_autoinit(TARGETS test_converters MODULES ${VTK_LIBRARIES})
ptet_add_test(test_cli
  SOURCES tools/test_cli.cpp
  LIBS ptet_converters)
vtk_module_autoinit(TARGETS test_cli MODULES ${VTK_LIBRARIES})

# --- the archive: codec and HDF5 format ------------------------------------------------
ptet_add_test(test_archive
  SOURCES archive/test_archive.cpp archive/test_damage.cpp archive/test_golden.cpp archive/test_archive_cli.cpp
          archive/test_h5_direct.cpp archive/test_star.cpp archive/test_prefix_code.cpp archive/test_reused_thread.cpp
          archive/test_spec_reader.cpp
          archive/archive_fixtures.cpp support/random_collapses.cpp
  LIBS ptet_format ptet_converters ptet_simplify ptet_quality ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS test_archive MODULES ${VTK_LIBRARIES})

# --- fuzz targets on their seeds and seeded mutations (tools/fuzz/) ------------------
ptet_add_test(test_fuzz
  SOURCES fuzz/test_fuzz_targets.cpp
  LIBS ptet_fuzz_targets)
vtk_module_autoinit(TARGETS test_fuzz MODULES ${VTK_LIBRARIES})
