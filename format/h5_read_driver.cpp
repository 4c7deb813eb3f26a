#include "format/h5_read_driver.h"

#include <H5FDpublic.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <new>

namespace ptet::h5 {

namespace {

// Blocks of 16 KiB, 8 of them: the metadata a small level touches lies in a few clusters (the
// superblock and the groups' headers at the start, each dataset's header and chunk index by its
// data), each within a block or two.
constexpr std::size_t kBlockBytes = 16 * 1024;
constexpr int kBlocks = 8;

struct CachedFile {
    H5FD_t pub{};  // first: HDF5 sees a CachedFile as its H5FD_t
    int fd = -1;
    dev_t device = 0;
    ino_t inode = 0;
    haddr_t eoa = 0, eof = 0;
    struct Block {
        haddr_t start = HADDR_UNDEF;
        unsigned long used = 0;  // the read that last used it, for the least recently used
        unsigned char bytes[kBlockBytes];  // not zeroed: a block is read before it is used
    };
    Block blocks[kBlocks];
    unsigned long reads = 0;
};

// What HDF5's POSIX driver reports as its largest address.
constexpr haddr_t kMaxAddress = (haddr_t(1) << (8 * sizeof(off_t) - 1)) - 1;

herr_t report(H5E_minor_t what, const char* message) {
    H5Epush2(H5E_DEFAULT, __FILE__, "ptet cached read driver", __LINE__, H5E_ERR_CLS, H5E_VFL, what, "%s", message);
    return -1;
}

// `size` bytes at `offset`, zeros past the end of the file (as the POSIX driver reads them).
bool read_fully(int fd, haddr_t offset, std::size_t size, unsigned char* out) {
    while (size > 0) {
        const ssize_t n = pread(fd, out, size, static_cast<off_t>(offset));
        if (n < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        if (n == 0) {
            std::memset(out, 0, size);
            return true;
        }
        out += n;
        size -= static_cast<std::size_t>(n);
        offset += static_cast<haddr_t>(n);
    }
    return true;
}

H5FD_t* open_file(const char* name, unsigned flags, hid_t, haddr_t maxaddr) {
    if (flags & (H5F_ACC_RDWR | H5F_ACC_TRUNC | H5F_ACC_CREAT | H5F_ACC_EXCL)) {
        report(H5E_CANTOPENFILE, "the cached read driver opens files for reading only");
        return nullptr;
    }
    if (name == nullptr || *name == '\0' || maxaddr == 0 || maxaddr == HADDR_UNDEF || maxaddr > kMaxAddress) {
        report(H5E_BADVALUE, "invalid file name or address range");
        return nullptr;
    }
    const int fd = ::open(name, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        report(H5E_CANTOPENFILE, std::strerror(errno));
        return nullptr;
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        ::close(fd);
        report(H5E_BADFILE, "cannot stat the file");
        return nullptr;
    }
    auto* file = new (std::nothrow) CachedFile;
    if (file == nullptr) {
        ::close(fd);
        report(H5E_CANTALLOC, "no memory for the file's blocks");
        return nullptr;
    }
    file->fd = fd;
    file->device = st.st_dev;
    file->inode = st.st_ino;
    file->eof = static_cast<haddr_t>(st.st_size);
    return &file->pub;
}

herr_t close_file(H5FD_t* f) {
    auto* file = reinterpret_cast<CachedFile*>(f);
    const int rc = ::close(file->fd);
    delete file;
    return rc == 0 ? 0 : report(H5E_CANTCLOSEFILE, "cannot close the file");
}

int compare(const H5FD_t* a, const H5FD_t* b) {
    const auto* x = reinterpret_cast<const CachedFile*>(a);
    const auto* y = reinterpret_cast<const CachedFile*>(b);
    if (x->device != y->device) return x->device < y->device ? -1 : 1;
    if (x->inode != y->inode) return x->inode < y->inode ? -1 : 1;
    return 0;
}

herr_t query(const H5FD_t*, unsigned long* flags) {
    // As the POSIX driver: HDF5 may aggregate and accumulate metadata and sieve raw data.
    if (flags) {
        *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
                 H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_POSIX_COMPAT_HANDLE | H5FD_FEAT_DEFAULT_VFD_COMPATIBLE;
    }
    return 0;
}

haddr_t get_eoa(const H5FD_t* f, H5FD_mem_t) { return reinterpret_cast<const CachedFile*>(f)->eoa; }

herr_t set_eoa(H5FD_t* f, H5FD_mem_t, haddr_t addr) {
    reinterpret_cast<CachedFile*>(f)->eoa = addr;
    return 0;
}

haddr_t get_eof(const H5FD_t* f, H5FD_mem_t) { return reinterpret_cast<const CachedFile*>(f)->eof; }

herr_t get_handle(H5FD_t* f, hid_t, void** handle) {
    if (handle == nullptr) return report(H5E_BADVALUE, "no place for the file handle");
    *handle = &reinterpret_cast<CachedFile*>(f)->fd;
    return 0;
}

// The block starting at `start`, read if no slot holds it (into the least recently used).
const unsigned char* block_at(CachedFile& file, haddr_t start) {
    CachedFile::Block* oldest = &file.blocks[0];
    for (auto& b : file.blocks) {
        if (b.start == start) {
            b.used = file.reads;
            return b.bytes;
        }
        if (b.used < oldest->used) oldest = &b;
    }
    oldest->start = HADDR_UNDEF;
    if (!read_fully(file.fd, start, kBlockBytes, oldest->bytes)) return nullptr;
    oldest->start = start;
    oldest->used = file.reads;
    return oldest->bytes;
}

herr_t read(H5FD_t* f, H5FD_mem_t type, hid_t, haddr_t addr, size_t size, void* buffer) {
    auto& file = *reinterpret_cast<CachedFile*>(f);
    if (addr == HADDR_UNDEF || addr > kMaxAddress || size > kMaxAddress - addr) {
        return report(H5E_OVERFLOW, "address out of range");
    }
    auto* out = static_cast<unsigned char*>(buffer);
    ++file.reads;
    // Raw data is read once, where it lies; so is anything as large as a block.
    if (type == H5FD_MEM_DRAW || size >= kBlockBytes) {
        return read_fully(file.fd, addr, size, out) ? 0 : report(H5E_READERROR, std::strerror(errno));
    }
    while (size > 0) {
        const haddr_t start = addr / kBlockBytes * kBlockBytes;
        const unsigned char* block = block_at(file, start);
        if (block == nullptr) return report(H5E_READERROR, std::strerror(errno));
        const std::size_t skip = static_cast<std::size_t>(addr - start);
        const std::size_t take = std::min(size, kBlockBytes - skip);
        std::memcpy(out, block + skip, take);
        out += take;
        addr += take;
        size -= take;
    }
    return 0;
}

herr_t write(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, size_t, const void*) {
    return report(H5E_WRITEERROR, "the cached read driver does not write");
}

// No lock callback: a reader needs none (an archive is written under another name and renamed),
// and file systems without flock() still read.
const H5FD_class_t kDriver = {
    "ptet_cached_read",  // name
    kMaxAddress,         // maxaddr
    H5F_CLOSE_WEAK,      // fc_degree
    nullptr,             // terminate
    nullptr,             // sb_size
    nullptr,             // sb_encode
    nullptr,             // sb_decode
    0,                   // fapl_size
    nullptr,             // fapl_get
    nullptr,             // fapl_copy
    nullptr,             // fapl_free
    0,                   // dxpl_size
    nullptr,             // dxpl_copy
    nullptr,             // dxpl_free
    open_file,           // open
    close_file,          // close
    compare,             // cmp
    query,               // query
    nullptr,             // get_type_map
    nullptr,             // alloc
    nullptr,             // free
    get_eoa,             // get_eoa
    set_eoa,             // set_eoa
    get_eof,             // get_eof
    get_handle,          // get_handle
    read,                // read
    write,               // write
    nullptr,             // flush
    nullptr,             // truncate
    nullptr,             // lock
    nullptr,             // unlock
    H5FD_FLMAP_DICHOTOMY // fl_map: metadata and raw data apart, as the POSIX driver
};

}  // namespace

hid_t cached_read_access() {
    static hid_t driver = -1;
    static std::once_flag once;
    std::call_once(once, [] { driver = H5FDregister(&kDriver); });
    if (driver < 0) return -1;
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0) return -1;
    if (H5Pset_driver(fapl, driver, nullptr) < 0) {
        H5Pclose(fapl);
        return -1;
    }
    return fapl;
}

}  // namespace ptet::h5
