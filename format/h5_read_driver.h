#pragma once
// A read-only HDF5 file driver that keeps the file's metadata reads in a few cached blocks.
//
// HDF5 reads an object header, a link or a chunk index entry with a read of its own: opening an
// archive and reading a small level made some 70 preads, a third of them within the same few
// kilobytes. This driver serves metadata from aligned blocks it reads whole (raw data and large
// reads go straight to the file), so that a small level costs a handful of system calls. It
// reads what HDF5's POSIX driver reads: the same bytes, zeros past the end of the file.

#include <hdf5.h>

namespace ptet::h5 {

// A file access property list (to close with H5Pclose) that opens files read-only through the
// driver, or -1 if HDF5 does not take it (the caller then opens with HDF5's own driver).
hid_t cached_read_access();

}  // namespace ptet::h5
