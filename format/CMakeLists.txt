# The HDF5 archive: layout, level index, checkpoints, checksums, VTKHDF preview (spec/FORMAT.md).
add_library(ptet_format STATIC
  h5.cpp
  h5_read_driver.cpp
  archive.cpp
  archive_read.cpp
)
target_link_libraries(ptet_format PUBLIC ptet_codec ptet_progressive HDF5::HDF5 PRIVATE ZLIB::ZLIB PkgConfig::LIBDEFLATE)
