# Mesh formats: one folder per format (reader + writer), one table keyed by extension.
add_library(ptet_converters STATIC
  converters.cpp
  text_io.cpp
  byte_reader.cpp
  vtk_cells.cpp
  vtk_legacy/vtk_legacy_reader.cpp
  vtk_legacy/vtk_legacy_writer.cpp
  gmsh/gmsh_reader.cpp
  gmsh/gmsh_writer.cpp
  medit/medit_keywords.cpp
  medit/medit_reader.cpp
  medit/medit_writer.cpp
  vtu/vtk_messages.cpp
  vtu/group_names.cpp
  vtu/vtu_appended.cpp
  vtu/vtu_reader.cpp
  vtu/vtu_writer.cpp
  tetgen/tetgen_reader.cpp
  tetgen/tetgen_writer.cpp
  off/off_reader.cpp
  off/off_writer.cpp
)
target_link_libraries(ptet_converters PUBLIC ptet_mesh ${VTK_LIBRARIES} PRIVATE ptet_common PkgConfig::LIBDEFLATE)
