#pragma once
// A thin RAII layer over the HDF5 C API (1.10). Every library call is wrapped once here:
// its return is checked and a failure becomes one ptet::Error that names the file, the
// object and the HDF5 error stack. Handles close themselves. Creation properties are small
// typed objects. Nothing else in ptet calls HDF5 directly.
#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ptet::h5 {

// Every group keeps up to this many links, and every object up to this many attributes, in its
// checksummed object header (h5.cpp, keep_compact); more go to HDF5's dense storage.
constexpr unsigned kCompactLinks = 256;
constexpr unsigned kCompactAttributes = 1024;

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle() = default;
    Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
    ~Handle() { reset(); }
    Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
    Handle& operator=(Handle&& other) noexcept;
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    hid_t id() const { return id_; }
    bool valid() const { return id_ >= 0; }
    void reset();
    // Gives up ownership without closing.
    hid_t release() {
        const hid_t id = id_;
        id_ = -1;
        return id;
    }

private:
    hid_t id_ = -1;
    Closer closer_ = nullptr;
};

// Element types we store, mapped to HDF5's native and little-endian file types.
template <class T>
struct Type;
template <> struct Type<std::int8_t> { static hid_t memory() { return H5T_NATIVE_INT8; } static hid_t file() { return H5T_STD_I8LE; } };
template <> struct Type<std::uint8_t> { static hid_t memory() { return H5T_NATIVE_UINT8; } static hid_t file() { return H5T_STD_U8LE; } };
template <> struct Type<std::int32_t> { static hid_t memory() { return H5T_NATIVE_INT32; } static hid_t file() { return H5T_STD_I32LE; } };
template <> struct Type<std::uint32_t> { static hid_t memory() { return H5T_NATIVE_UINT32; } static hid_t file() { return H5T_STD_U32LE; } };
template <> struct Type<std::int64_t> { static hid_t memory() { return H5T_NATIVE_INT64; } static hid_t file() { return H5T_STD_I64LE; } };
template <> struct Type<float> { static hid_t memory() { return H5T_NATIVE_FLOAT; } static hid_t file() { return H5T_IEEE_F32LE; } };
template <> struct Type<double> { static hid_t memory() { return H5T_NATIVE_DOUBLE; } static hid_t file() { return H5T_IEEE_F64LE; } };

// Dataset creation: chunk rows (0 = about 512 KiB per chunk), shuffle, deflate level (0 = off),
// Fletcher32 checksum. Without any filter and chunk_rows 0 the layout is contiguous. Times are
// never tracked.
struct DatasetOptions {
    std::uint64_t chunk_rows = 0;
    bool shuffle = true;
    int deflate = 6;
    bool fletcher32 = true;
};

class Group;

class Dataset {
public:
    Dataset(Handle handle, std::string file, std::string path)
        : handle_(std::move(handle)), file_(std::move(file)), path_(std::move(path)) {}
    const std::string& path() const { return path_; }
    std::vector<std::uint64_t> shape() const;
    // Bytes the dataset takes in the file (after filters).
    std::uint64_t storage_size() const;
    // Rows per HDF5 chunk (0: not chunked): a reader of a few rows decodes whole chunks.
    std::uint64_t chunk_rows() const;
    // Whether the stored element type is a float / signed / unsigned integer of `bytes` bytes.
    bool element_is(H5T_class_t cls, std::size_t bytes, bool is_signed = true) const;

    // Every read first checks that the dataset holds what its extent claims, as this library
    // writes it: every chunk stored, no external or virtual storage, no filter but shuffle,
    // deflate and Fletcher32, and no more bytes than deflate could have packed into what is
    // stored. HDF5 would give fill values for what is missing, so a small damaged file could
    // claim gigabytes, or a mesh of zeros. Nothing is allocated before the check.
    template <class T>
    std::vector<T> read() const {
        std::vector<T> out(static_cast<std::size_t>(stored().elements));
        read_raw(Type<T>::memory(), out.data());
        return out;
    }
    // Rows [first, first + count) of a dataset of rank 1 or 2.
    template <class T>
    std::vector<T> read_rows(std::uint64_t first, std::uint64_t count) const {
        std::vector<T> out;
        read_rows_into(first, count, out);
        return out;
    }
    // The same into `out`, whose storage is reused when large enough.
    template <class T>
    void read_rows_into(std::uint64_t first, std::uint64_t count, std::vector<T>& out) const {
        const Stored& s = stored();
        check_rows(first, count);
        out.resize(static_cast<std::size_t>(count * s.width));
        read_rows_raw(Type<T>::memory(), first, count, out.data());
    }
    hid_t id() const { return handle_.id(); }

    // The whole dataset into `out` (element_count() elements of `memory_type`), chunk by chunk
    // past HDF5's filter pipeline, when it is stored as this library writes it: chunked by whole
    // rows, in the memory type, with no filter but shuffle, deflate and Fletcher32 in that order.
    // Returns false otherwise, or on anything unexpected in a chunk (a checksum that differs
    // included): read() then takes HDF5's own path, which reports what is wrong.
    bool read_chunks_directly(hid_t memory_type, void* out) const;
    // The same for rows [first, first + count) of a dataset of rank 1 or 2 (the chunks holding
    // them are decoded whole, the rows asked for copied out).
    bool read_rows_directly(hid_t memory_type, std::uint64_t first, std::uint64_t count, void* out) const;

private:
    // What a read needs to know of the dataset, asked of HDF5 once per handle, and checked.
    struct Stored {
        std::vector<std::uint64_t> dims;
        std::uint64_t elements = 0, width = 1;  // width: columns of a rank-2 dataset
        Handle type;
        std::size_t element_bytes = 0;
        std::uint64_t chunk_rows = 0;  // 0: not chunked by whole rows
        bool shuffled = false, deflated = false, summed = false;
        bool in_pipeline_order = false;  // its filters are shuffle, deflate, Fletcher32 in this order
    };
    const Stored& stored() const;
    std::uint64_t element_count() const;
    void check_rows(std::uint64_t first, std::uint64_t count) const;
    void read_raw(hid_t memory_type, void* out) const;
    void read_rows_raw(hid_t memory_type, std::uint64_t first, std::uint64_t count, void* out) const;

    Handle handle_;
    std::string file_, path_;
    mutable std::unique_ptr<const Stored> stored_;
};

class Group {
public:
    Group(Handle handle, std::string file, std::string path)
        : handle_(std::move(handle)), file_(std::move(file)), path_(std::move(path)) {}

    Group create_group(const std::string& name) const;
    Group open_group(const std::string& name) const;
    bool exists(const std::string& name) const;
    std::vector<std::string> member_names() const;  // in name order

    // Writes a dataset of `rows` x `width` (width 0: rank 1) elements.
    template <class T>
    void write(const std::string& name, const std::vector<T>& data, std::uint64_t width = 0,
               const DatasetOptions& options = {}) const {
        write_raw(name, Type<T>::file(), Type<T>::memory(), data.data(), data.size(), width, options);
    }
    Dataset open_dataset(const std::string& name) const;
    // A second name for dataset `from_name` of `from`: one object, stored once.
    void link(const std::string& name, const Group& from, const std::string& from_name) const;

    // Attributes: scalars, small arrays and fixed-length ASCII strings.
    template <class T>
    void set_attribute(const std::string& name, const std::vector<T>& values) const {
        set_attribute_raw(name, Type<T>::file(), Type<T>::memory(), values.data(), values.size());
    }
    template <class T>
    void set_attribute(const std::string& name, T value) const {
        set_attribute(name, std::vector<T>{value});
    }
    void set_string_attribute(const std::string& name, const std::string& value) const;
    bool has_attribute(const std::string& name) const;
    template <class T>
    std::vector<T> attribute(const std::string& name) const {
        std::vector<T> out;
        read_attribute_raw(name, Type<T>::memory(), [&](std::size_t n) {
            out.resize(n);
            return static_cast<void*>(out.data());
        });
        return out;
    }
    std::string string_attribute(const std::string& name) const;
    std::vector<std::string> attribute_names() const;

    hid_t id() const { return handle_.id(); }
    const std::string& path() const { return path_; }
    const std::string& file() const { return file_; }

private:
    std::string child(const std::string& name) const { return path_ == "/" ? "/" + name : path_ + "/" + name; }
    void write_raw(const std::string& name, hid_t file_type, hid_t memory_type, const void* data, std::size_t count,
                   std::uint64_t width, const DatasetOptions& options) const;
    void set_attribute_raw(const std::string& name, hid_t file_type, hid_t memory_type, const void* data,
                           std::size_t count) const;
    Handle open_attribute(const std::string& name) const;
    // Reads the attribute as `memory_type` into room(its element count), with one open of it.
    void read_attribute_raw(const std::string& name, hid_t memory_type, const std::function<void*(std::size_t)>& room) const;

    Handle handle_;
    std::string file_, path_;
};

class File {
public:
    // A new file (truncating), in the HDF5 1.10 file format (superblock 3, object header 2,
    // fixed-array chunk indexes): metadata then carries checksums. No times are tracked.
    // Errors name `shown_as` if given (the final name of a file written under a temporary one).
    static File create(const std::string& path, const std::string& shown_as = {});
    static File open_read(const std::string& path);
    Group root() const;
    void flush() const;
    void close();
    const std::string& path() const { return path_; }

private:
    File(Handle handle, std::string path) : handle_(std::move(handle)), path_(std::move(path)) {}
    Handle handle_;
    std::string path_;
};

// Throws ptet::Error "FILE: PLACE: WHAT (HDF5: <stack>)". Exposed for the few checks made
// outside the wrappers.
[[noreturn]] void fail(const std::string& file, const std::string& place, const std::string& what);

}  // namespace ptet::h5
