# The vsplit stream <-> bytes: prediction, quantization, range coding; no HDF5 here.
add_library(ptet_codec STATIC
  bytes.cpp
  incidence.cpp  # vertex -> tets lists in one pool
  replay.cpp
  encoder.cpp
  decoder.cpp
  prefix_code.cpp  # static prefix codes and raw bits (checkpoint 3)
)
target_link_libraries(ptet_codec PUBLIC ptet_progressive ptet_mesh PRIVATE ZLIB::ZLIB)
