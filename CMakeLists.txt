cmake_minimum_required(VERSION 3.18)
# C is enabled because Debian's VTK package runs a C try_compile in its bundled FindHDF5.
project(ptet VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PTET_BUILD_TESTS "Build the Catch2 test suite" ON)
option(PTET_BUILD_BENCH "Build the benchmark harness (links VTK's decimator)" ON)
option(PTET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PTET_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers), tools/fuzz/README.md" OFF)

# --- Dependencies -----------------------------------------------------------
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy IOHDF FiltersCore)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)

# --- Interface targets: warnings and sanitizers, linked by everything we build
add_library(ptet_warnings INTERFACE)
target_compile_options(ptet_warnings INTERFACE -Wall -Wextra)

add_library(ptet_sanitizers INTERFACE)
if(PTET_SANITIZE)
  target_compile_options(ptet_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(ptet_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
if(PTET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PTET_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  target_compile_options(ptet_sanitizers INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(ptet_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

add_library(ptet_build_flags INTERFACE)
target_link_libraries(ptet_build_flags INTERFACE ptet_warnings ptet_sanitizers)
target_include_directories(ptet_build_flags INTERFACE ${PROJECT_SOURCE_DIR})
# Archive values are decoded bit for bit (spec/FORMAT.md 3.2: a quantized value is a rounded
# product, then a rounded sum): no multiply-add may be fused, whatever -march a build adds.
target_compile_options(ptet_build_flags INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>)

# --- Libraries, lowest layer first (dependencies point down this list) ------
add_subdirectory(common)        # error type, atomic output files, checked text parsing
add_subdirectory(mesh)          # TetMesh, topology, geometry, validity
add_subdirectory(converters)    # VTU, TetGen, OFF behind one extension table
add_subdirectory(progressive)   # vsplit records, Progressive, level extraction
add_subdirectory(simplify)      # edge-collapse simplifier
add_subdirectory(quality)       # comparison of a simplified mesh with its original
add_subdirectory(codec)         # vsplit stream <-> bytes
add_subdirectory(format)        # the HDF5 archive
add_subdirectory(tools)         # the ptet command line

if(PTET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PTET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
