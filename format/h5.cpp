#include "format/h5.h"

#include "common/deflate_handles.h"
#include "common/error.h"
#include "format/h5_read_driver.h"

#include <libdeflate.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cstring>
#include <memory>
#include <mutex>

namespace ptet::h5 {

namespace {

// HDF5 prints its error stack to stderr unless told not to; we collect it instead.
void silence_library() {
    static std::once_flag once;
    std::call_once(once, [] {
        // No clean-up at exit: after a failed write (a full disk) HDF5 1.10 cannot close the
        // file, and its exit handler crashed closing it again. Every file is closed explicitly.
        H5dont_atexit();
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        // An archive needs only the built-in filters: a file naming another must not make HDF5
        // load a plugin library from its search path.
        H5PLset_loading_state(0);
    });
}

struct ErrorStack {
    std::string outer;   // the outermost entries: what failed
    std::string system;  // the system's message, when a system call failed (a full disk, say)
};

herr_t collect(unsigned n, const H5E_error2_t* e, void* data) {
    auto* stack = static_cast<ErrorStack*>(data);
    const char* desc = e->desc ? e->desc : "";
    // The file driver's entry, the innermost, quotes the system's message among its details.
    constexpr const char* kSystem = "error message = '";
    if (const char* at = std::strstr(desc, kSystem)) {
        at += std::strlen(kSystem);
        if (const char* end = std::strchr(at, '\'')) stack->system.assign(at, end);
    }
    if (n >= 4) return 0;
    if (!stack->outer.empty()) stack->outer.append("; ");
    stack->outer.append(e->func_name ? e->func_name : "?");
    stack->outer.append(": ");
    // Without the details some entries append (the time, file names, flags, over several lines).
    std::string text(desc);
    text = text.substr(0, std::min({text.find(": time = "), text.find(": name = "), text.find('\n')}));
    stack->outer.append(text);
    return 0;
}

ErrorStack error_stack() {
    ErrorStack stack;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect, &stack);
    H5Eclear2(H5E_DEFAULT);
    return stack;
}

template <class T>
T check(T result, const std::string& file, const std::string& place, const char* what) {
    if (result < 0) fail(file, place, what);
    return result;
}

Handle property_list(hid_t cls, const std::string& file) {
    return Handle(check(H5Pcreate(cls), file, "", "cannot create a property list"), H5Pclose);
}

// Links and attributes kept in their object's header, not in the dense storage HDF5 moves them
// to past 8 (a fractal heap and a B-tree): a version-2 object header is checksummed as a whole,
// the heap's blocks are not, and HDF5 1.10 can crash on a damaged one (fuzz_archive found it
// freeing a wild pointer while listing a group's links). Up to a point only: HDF5 adds to a
// header in time that grows with what it holds, so 1,000 links took 1.3 s and 20,000
// attributes 13 s; past the caps (a field with that many named values) the storage is dense.
// `plist` is a group's, a dataset's or the file's creation list (the root group's).
void keep_compact(hid_t plist, bool links, const std::string& file, const std::string& place) {
    check(H5Pset_attr_phase_change(plist, kCompactAttributes, kCompactAttributes), file, place, "cannot keep the attributes compact");
    if (links) check(H5Pset_link_phase_change(plist, kCompactLinks, kCompactLinks), file, place, "cannot keep the links compact");
}

// Why an object could not be opened, asked without losing the failure's error stack (the
// message shows it): it is there but cannot be opened, it is not there, or the lookup itself
// fails (the group's links or attributes cannot be read). `lookup` is H5Lexists or H5Aexists,
// called on failure only.
template <class Lookup>
std::string reason_after_failure(Lookup lookup, const std::string& there, const std::string& missing) {
    const hid_t stack = H5Eget_current_stack();
    const htri_t found = lookup();
    if (stack >= 0) H5Eset_current_stack(stack);
    if (found > 0) return there;
    if (found == 0) return missing;
    return there + " (nor can it be looked up: the file is damaged there)";
}

}  // namespace

namespace {

[[noreturn]] void throw_with(const std::string& file, const std::string& place, const std::string& what, const ErrorStack& stack) {
    std::string message = describe_location(file, place, stack.system.empty() ? what : what + ": " + stack.system);
    if (!stack.outer.empty()) message += " (HDF5: " + stack.outer + ")";
    throw Error(message);
}

}  // namespace

void fail(const std::string& file, const std::string& place, const std::string& what) { throw_with(file, place, what, error_stack()); }

Handle& Handle::operator=(Handle&& other) noexcept {
    if (this != &other) {
        reset();
        id_ = other.id_;
        closer_ = other.closer_;
        other.id_ = -1;
    }
    return *this;
}

void Handle::reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = -1;
}

// --- File ------------------------------------------------------------------------

// Not paged (H5F_FSPACE_STRATEGY_PAGE): read through a page buffer, HDF5 1.10 copies past the
// end of a page when it reads an object header speculatively (AddressSanitizer, in H5PB_read).
File File::create(const std::string& path, const std::string& shown_as) {
    silence_library();
    const std::string& name = shown_as.empty() ? path : shown_as;
    Handle fcpl = property_list(H5P_FILE_CREATE, name);
    check(H5Pset_obj_track_times(fcpl.id(), false), name, "", "cannot switch off time tracking");
    keep_compact(fcpl.id(), true, name, "/");
    Handle fapl = property_list(H5P_FILE_ACCESS, name);
    check(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V110, H5F_LIBVER_V110), name, "", "cannot set the format bounds");
    // close() closes the file itself, and the groups and datasets still open with it: by default
    // HDF5 would wait for the last of them, and that late flush could fail unreported.
    check(H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG), name, "", "cannot set the close degree");
    const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id());
    if (id < 0) fail(name, "", "cannot create the HDF5 file");
    return File(Handle(id, H5Fclose), name);
}

File File::open_read(const std::string& path) {
    silence_library();
    // Opened first and asked what it is only on failure: a second open (of the superblock) on
    // every read would cost as much as a tenth of reading a small level.
    // Closed once the open's error stack is read (any HDF5 call clears it).
    const Handle access(cached_read_access(), H5Pclose);
    const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.valid() ? access.id() : H5P_DEFAULT);
    if (id < 0) {
        // The open's own error stack says why (a truncated file, say); asking what the file is
        // would replace it. Not for a file that is no HDF5 at all: there the stack adds only
        // HDF5's open record (with its time, over two lines) to what the message says.
        const hid_t stack = H5Eget_current_stack();
        const bool hdf5 = H5Fis_hdf5(path.c_str()) > 0;
        if (!hdf5) {
            if (stack >= 0) H5Eclose_stack(stack);
            fail(path, "", "expected an HDF5 file, found none (missing, unreadable or damaged superblock)");
        }
        if (stack >= 0) H5Eset_current_stack(stack);
        fail(path, "", "cannot open the HDF5 file");
    }
    return File(Handle(id, H5Fclose), path);
}

Group File::root() const {
    const hid_t id = H5Gopen2(handle_.id(), "/", H5P_DEFAULT);
    if (id < 0) fail(path_, "/", "cannot open the root group");
    return Group(Handle(id, H5Gclose), path_, "/");
}

void File::flush() const { check(H5Fflush(handle_.id(), H5F_SCOPE_GLOBAL), path_, "", "cannot flush the file"); }

void File::close() {
    if (!handle_.valid()) return;
    // Ownership goes first, so that a failed close is not retried by the destructor. Flushed
    // first, so that a write that fails (a full disk) is reported, not only a close that does.
    const hid_t id = handle_.release();
    const bool flushed = H5Fflush(id, H5F_SCOPE_GLOBAL) >= 0;
    if (!flushed) {
        const ErrorStack stack = error_stack();
        H5Fclose(id);
        throw_with(path_, "", "cannot write the file", stack);
    }
    if (H5Fclose(id) < 0) fail(path_, "", "cannot close the file");
}

// --- Group -----------------------------------------------------------------------

Group Group::create_group(const std::string& name) const {
    Handle gcpl = property_list(H5P_GROUP_CREATE, file_);
    check(H5Pset_obj_track_times(gcpl.id(), false), file_, child(name), "cannot switch off time tracking");
    keep_compact(gcpl.id(), true, file_, child(name));
    const hid_t id = H5Gcreate2(handle_.id(), name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT);
    if (id < 0) fail(file_, child(name), "cannot create the group");
    return Group(Handle(id, H5Gclose), file_, child(name));
}

// Opens first and looks up the link only on failure, to say which failure: one lookup less per
// object on every read.
Group Group::open_group(const std::string& name) const {
    const hid_t id = H5Gopen2(handle_.id(), name.c_str(), H5P_DEFAULT);
    if (id < 0) {
        fail(file_, child(name), reason_after_failure([&] { return H5Lexists(handle_.id(), name.c_str(), H5P_DEFAULT); },
                                                      "cannot open the group", "expected a group, found nothing"));
    }
    return Group(Handle(id, H5Gclose), file_, child(name));
}

bool Group::exists(const std::string& name) const {
    const htri_t rc = H5Lexists(handle_.id(), name.c_str(), H5P_DEFAULT);
    if (rc < 0) fail(file_, child(name), "cannot look up the link");
    return rc > 0;
}

// One pass of HDF5's iteration, in increasing name order: by index, HDF5 builds and sorts a
// compact header's whole table again for every name.
namespace {
struct Names {
    std::vector<std::string> names;
    bool too_long = false;
    herr_t add(const char* name) {
        const std::size_t n = std::strlen(name);
        if (n > 4096) {
            too_long = true;
            return -1;
        }
        names.emplace_back(name, n);
        return 0;
    }
};
}  // namespace

std::vector<std::string> Group::member_names() const {
    Names out;
    hsize_t at = 0;
    const auto add = [](hid_t, const char* name, const H5L_info_t*, void* data) { return static_cast<Names*>(data)->add(name); };
    if (H5Literate(handle_.id(), H5_INDEX_NAME, H5_ITER_INC, &at, add, &out) < 0 || out.too_long) {
        fail(file_, path_, "cannot read a member name");
    }
    return std::move(out.names);
}

void Group::write_raw(const std::string& name, hid_t file_type, hid_t memory_type, const void* data, std::size_t count,
                      std::uint64_t width, const DatasetOptions& options) const {
    const std::string place = child(name);
    const int rank = width == 0 ? 1 : 2;
    const hsize_t rows = width == 0 ? count : count / width;
    const hsize_t dims[2] = {rows, width};
    Handle space(check(H5Screate_simple(rank, dims, nullptr), file_, place, "cannot create a dataspace"), H5Sclose);
    Handle dcpl = property_list(H5P_DATASET_CREATE, file_);
    check(H5Pset_obj_track_times(dcpl.id(), false), file_, place, "cannot switch off time tracking");
    keep_compact(dcpl.id(), false, file_, place);
    const bool filtered = options.shuffle || options.deflate > 0 || options.fletcher32;
    if (rows > 0 && (filtered || options.chunk_rows > 0)) {
        const std::size_t element = H5Tget_size(file_type);
        const std::uint64_t row_bytes = element * (width == 0 ? 1 : width);
        std::uint64_t chunk = options.chunk_rows;
        if (chunk == 0) chunk = std::max<std::uint64_t>(1, (std::uint64_t(512) << 10) / row_bytes);  // ~512 KiB
        chunk = std::min<std::uint64_t>(chunk, rows);
        const hsize_t chunk_dims[2] = {chunk, width};
        check(H5Pset_chunk(dcpl.id(), rank, chunk_dims), file_, place, "cannot set the chunk shape");
        if (options.shuffle) check(H5Pset_shuffle(dcpl.id()), file_, place, "cannot add the shuffle filter");
        if (options.deflate > 0) {
            check(H5Pset_deflate(dcpl.id(), static_cast<unsigned>(options.deflate)), file_, place, "cannot add deflate");
        }
        if (options.fletcher32) check(H5Pset_fletcher32(dcpl.id()), file_, place, "cannot add Fletcher32");
    }
    Handle set(H5Dcreate2(handle_.id(), name.c_str(), file_type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
               H5Dclose);
    if (!set.valid()) fail(file_, place, "cannot create the dataset");
    if (rows > 0) {
        check(H5Dwrite(set.id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file_, place, "cannot write the dataset");
    }
}

void Group::link(const std::string& name, const Group& from, const std::string& from_name) const {
    check(H5Lcreate_hard(from.id(), from_name.c_str(), handle_.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), file_,
          child(name), "cannot link a dataset");
}

Dataset Group::open_dataset(const std::string& name) const {
    const hid_t id = H5Dopen2(handle_.id(), name.c_str(), H5P_DEFAULT);
    if (id < 0) {
        fail(file_, child(name), reason_after_failure([&] { return H5Lexists(handle_.id(), name.c_str(), H5P_DEFAULT); },
                                                      "cannot open the dataset", "expected a dataset, found nothing"));
    }
    return Dataset(Handle(id, H5Dclose), file_, child(name));
}

void Group::set_attribute_raw(const std::string& name, hid_t file_type, hid_t memory_type, const void* data,
                              std::size_t count) const {
    const std::string place = path_ + "@" + name;
    const hsize_t dims[1] = {count};
    Handle space(check(H5Screate_simple(1, dims, nullptr), file_, place, "cannot create a dataspace"), H5Sclose);
    Handle attr(H5Acreate2(handle_.id(), name.c_str(), file_type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) fail(file_, place, "cannot create the attribute");
    check(H5Awrite(attr.id(), memory_type, data), file_, place, "cannot write the attribute");
}

void Group::set_string_attribute(const std::string& name, const std::string& value) const {
    const std::string place = path_ + "@" + name;
    Handle type(check(H5Tcopy(H5T_C_S1), file_, place, "cannot copy a type"), H5Tclose);
    check(H5Tset_size(type.id(), std::max<std::size_t>(1, value.size())), file_, place, "cannot size the string");
    check(H5Tset_strpad(type.id(), H5T_STR_NULLPAD), file_, place, "cannot set string padding");
    check(H5Tset_cset(type.id(), H5T_CSET_ASCII), file_, place, "cannot set the character set");
    Handle space(check(H5Screate(H5S_SCALAR), file_, place, "cannot create a dataspace"), H5Sclose);
    Handle attr(H5Acreate2(handle_.id(), name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) fail(file_, place, "cannot create the attribute");
    std::string padded = value;
    if (padded.empty()) padded.push_back('\0');
    check(H5Awrite(attr.id(), type.id(), padded.data()), file_, place, "cannot write the attribute");
}

bool Group::has_attribute(const std::string& name) const {
    const htri_t rc = H5Aexists(handle_.id(), name.c_str());
    if (rc < 0) fail(file_, path_ + "@" + name, "cannot look up the attribute");
    return rc > 0;
}

Handle Group::open_attribute(const std::string& name) const {
    Handle attr(H5Aopen(handle_.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) {
        fail(file_, path_ + "@" + name, reason_after_failure([&] { return H5Aexists(handle_.id(), name.c_str()); },
                                                             "cannot open the attribute", "expected an attribute, found none"));
    }
    return attr;
}

void Group::read_attribute_raw(const std::string& name, hid_t memory_type,
                               const std::function<void*(std::size_t)>& room) const {
    const std::string place = path_ + "@" + name;
    const Handle attr = open_attribute(name);
    Handle space(check(H5Aget_space(attr.id()), file_, place, "cannot read the dataspace"), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    if (n < 0 || n > (1 << 20)) fail(file_, place, "attribute size out of range");
    Handle type(check(H5Aget_type(attr.id()), file_, place, "cannot read the type"), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type.id());
    if (cls != H5Tget_class(memory_type)) fail(file_, place, "attribute has an unexpected type class");
    void* out = room(static_cast<std::size_t>(n));
    if (n > 0) check(H5Aread(attr.id(), memory_type, out), file_, place, "cannot read the attribute");
}

std::string Group::string_attribute(const std::string& name) const {
    const std::string place = path_ + "@" + name;
    const Handle attr = open_attribute(name);
    Handle type(check(H5Aget_type(attr.id()), file_, place, "cannot read the type"), H5Tclose);
    if (H5Tget_class(type.id()) != H5T_STRING || H5Tis_variable_str(type.id()) != 0) {
        fail(file_, place, "expected a fixed-length string attribute");
    }
    Handle space(check(H5Aget_space(attr.id()), file_, place, "cannot read the dataspace"), H5Sclose);
    if (H5Sget_simple_extent_npoints(space.id()) != 1) fail(file_, place, "expected one string");
    const std::size_t size = H5Tget_size(type.id());
    if (size == 0 || size > (1 << 20)) fail(file_, place, "string size out of range");
    std::string value(size, '\0');
    check(H5Aread(attr.id(), type.id(), value.data()), file_, place, "cannot read the attribute");
    value.resize(std::find(value.begin(), value.end(), '\0') - value.begin());
    return value;
}

std::vector<std::string> Group::attribute_names() const {
    Names out;
    hsize_t at = 0;
    const auto add = [](hid_t, const char* name, const H5A_info_t*, void* data) { return static_cast<Names*>(data)->add(name); };
    if (H5Aiterate2(handle_.id(), H5_INDEX_NAME, H5_ITER_INC, &at, add, &out) < 0 || out.too_long) {
        fail(file_, path_, "cannot read an attribute name");
    }
    return std::move(out.names);
}

// --- Dataset ---------------------------------------------------------------------

std::vector<std::uint64_t> Dataset::shape() const {
    if (stored_) return stored_->dims;
    Handle space(check(H5Dget_space(handle_.id()), file_, path_, "cannot read the dataspace"), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.id());
    if (rank < 0 || rank > 2) fail(file_, path_, "expected a dataset of rank 1 or 2, found rank " + std::to_string(rank));
    hsize_t dims[2] = {0, 0};
    check(H5Sget_simple_extent_dims(space.id(), dims, nullptr), file_, path_, "cannot read the dimensions");
    return std::vector<std::uint64_t>(dims, dims + rank);
}

std::uint64_t Dataset::element_count() const { return stored().elements; }

std::uint64_t Dataset::storage_size() const { return H5Dget_storage_size(handle_.id()); }

// Deflate codes a run of 258 bytes in at least 2 bits: no stream inflates more than 1032-fold.
// The slack leaves room for the zlib and Fletcher-32 bytes of small chunks.
constexpr std::uint64_t kMaxInflation = 1032;
constexpr std::uint64_t kStoredSlack = std::uint64_t(64) << 10;

const Dataset::Stored& Dataset::stored() const {
    if (stored_) return *stored_;
    auto s = std::make_unique<Stored>();
    s->dims = shape();
    constexpr std::uint64_t kMaxElements = std::uint64_t(1) << 34;
    s->elements = 1;
    for (auto d : s->dims) {
        if (d != 0 && s->elements > kMaxElements / d) fail(file_, path_, "dataset too large");
        s->elements *= d;
    }
    s->width = s->dims.size() == 2 ? s->dims[1] : 1;
    s->type = Handle(check(H5Dget_type(handle_.id()), file_, path_, "cannot read the type"), H5Tclose);
    s->element_bytes = H5Tget_size(s->type.id());
    // Numbers of at most 8 bytes are all an archive stores in datasets.
    if (s->element_bytes == 0 || s->element_bytes > 16) fail(file_, path_, "an element type of " + std::to_string(s->element_bytes) + " bytes");
    const std::uint64_t bytes = s->elements * s->element_bytes;
    Handle dcpl(check(H5Dget_create_plist(handle_.id()), file_, path_, "cannot read the creation properties"), H5Pclose);
    if (H5Pget_external_count(dcpl.id()) != 0) fail(file_, path_, "its data lies in external files, which an archive never uses");
    const H5D_layout_t layout = H5Pget_layout(dcpl.id());
    if (layout == H5D_CONTIGUOUS || layout == H5D_COMPACT) {
        const std::uint64_t on_disk = storage_size();
        if (on_disk < bytes) {
            fail(file_, path_, "holds " + std::to_string(on_disk) + " bytes of the " + std::to_string(bytes) + " its extent claims");
        }
    } else if (layout == H5D_CHUNKED) {
        hsize_t chunk[2] = {0, 0};
        if (H5Pget_chunk(dcpl.id(), 2, chunk) != static_cast<int>(s->dims.size())) fail(file_, path_, "cannot read the chunk shape");
        int stage = 0;
        s->in_pipeline_order = true;
        const int filters = H5Pget_nfilters(dcpl.id());
        for (int i = 0; i < filters; ++i) {
            unsigned flags = 0, config = 0;
            std::size_t values = 0;
            char name[16];
            const H5Z_filter_t id = H5Pget_filter2(dcpl.id(), static_cast<unsigned>(i), &flags, &values, nullptr, sizeof name, name, &config);
            const int at = id == H5Z_FILTER_SHUFFLE ? 1 : id == H5Z_FILTER_DEFLATE ? 2 : id == H5Z_FILTER_FLETCHER32 ? 3 : 0;
            if (at == 0) fail(file_, path_, "uses HDF5 filter " + std::to_string(id) + "; expected only shuffle, deflate and Fletcher32");
            s->in_pipeline_order = s->in_pipeline_order && at > stage;
            stage = std::max(stage, at);
            s->shuffled |= at == 1;
            s->deflated |= at == 2;
            s->summed |= at == 3;
        }
        // Every chunk of the extent is written: HDF5 would give fill values for the others.
        std::uint64_t expected = s->elements == 0 ? 0 : 1;
        for (std::size_t i = 0; i < s->dims.size() && expected > 0; ++i) {
            if (chunk[i] == 0) fail(file_, path_, "a chunk shape with an empty side");
            expected *= (s->dims[i] + chunk[i] - 1) / chunk[i];
        }
        if (expected > 0) {
            Handle space(check(H5Dget_space(handle_.id()), file_, path_, "cannot read the dataspace"), H5Sclose);
            hsize_t allocated = 0;
            check(H5Dget_num_chunks(handle_.id(), space.id(), &allocated), file_, path_, "cannot count the chunks");
            if (allocated < expected) {
                fail(file_, path_, std::to_string(expected - allocated) + " of its " + std::to_string(expected) + " chunks are missing");
            }
            const std::uint64_t on_disk = storage_size();
            if (bytes > kMaxInflation * on_disk + kStoredSlack) {
                fail(file_, path_, "claims " + std::to_string(bytes) + " bytes, more than its " + std::to_string(on_disk) +
                                       " stored bytes inflate to");
            }
        }
        if (s->dims.size() == 1 || chunk[1] == s->width) s->chunk_rows = chunk[0];
    } else {
        fail(file_, path_, "a virtual dataset, which an archive never holds");
    }
    stored_ = std::move(s);
    return *stored_;
}

std::uint64_t Dataset::chunk_rows() const {
    Handle dcpl(check(H5Dget_create_plist(handle_.id()), file_, path_, "cannot read the creation properties"), H5Pclose);
    if (H5Pget_layout(dcpl.id()) != H5D_CHUNKED) return 0;
    hsize_t chunk[2] = {0, 0};
    return H5Pget_chunk(dcpl.id(), 2, chunk) >= 1 ? chunk[0] : 0;
}

bool Dataset::element_is(H5T_class_t cls, std::size_t bytes, bool is_signed) const {
    Handle type(check(H5Dget_type(handle_.id()), file_, path_, "cannot read the type"), H5Tclose);
    if (H5Tget_class(type.id()) != cls || H5Tget_size(type.id()) != bytes) return false;
    if (cls == H5T_INTEGER) return (H5Tget_sign(type.id()) == H5T_SGN_2) == is_signed;
    return true;
}

namespace {

// HDF5's Fletcher-32 (H5checksum.c): 16-bit big-endian words, sums folded every 360 words, an
// odd last byte as the high byte of a word.
std::uint32_t hdf5_fletcher32(const std::uint8_t* data, std::size_t size) {
    std::uint32_t sum1 = 0, sum2 = 0;
    std::size_t words = size / 2;
    while (words > 0) {
        const std::size_t run = std::min<std::size_t>(words, 360);
        words -= run;
        for (std::size_t i = 0; i < run; ++i, data += 2) {
            sum1 += static_cast<std::uint32_t>(data[0]) << 8 | data[1];
            sum2 += sum1;
        }
        sum1 = (sum1 & 0xFFFF) + (sum1 >> 16);
        sum2 = (sum2 & 0xFFFF) + (sum2 >> 16);
    }
    if (size % 2) {
        sum1 += static_cast<std::uint32_t>(*data) << 8;
        sum2 += sum1;
        sum1 = (sum1 & 0xFFFF) + (sum1 >> 16);
        sum2 = (sum2 & 0xFFFF) + (sum2 >> 16);
    }
    sum1 = (sum1 & 0xFFFF) + (sum1 >> 16);
    sum2 = (sum2 & 0xFFFF) + (sum2 >> 16);
    return sum2 << 16 | sum1;
}

// The shuffle filter stores byte b of every element as plane b; `count` elements of `width` bytes
// are gathered back from planes of `plane` bytes each.
void unshuffle(const std::uint8_t* planes, std::size_t plane, std::size_t width, std::size_t count, std::uint8_t* out) {
    if (width == 8) {
        std::size_t i = 0;
#if defined(__SSE2__)
        // 16 elements at a time: the eight planes' 16 bytes interleaved by bytes, then pairs, then
        // quads (a transpose in three rounds of unpacks), as the ids and values of a base or an
        // index are 8 bytes wide and read on every extraction.
        for (; i + 16 <= count; i += 16) {
            __m128i p[8];
            for (std::size_t b = 0; b < 8; ++b) p[b] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(planes + b * plane + i));
            __m128i pairs[8], quads[8];
            for (int k = 0; k < 4; ++k) {
                pairs[2 * k] = _mm_unpacklo_epi8(p[2 * k], p[2 * k + 1]);      // elements 0-7, bytes 2k, 2k+1
                pairs[2 * k + 1] = _mm_unpackhi_epi8(p[2 * k], p[2 * k + 1]);  // elements 8-15
            }
            for (int h = 0; h < 2; ++h) {  // h: elements 0-7 or 8-15
                quads[4 * h] = _mm_unpacklo_epi16(pairs[h], pairs[2 + h]);          // bytes 0-3 of elements 8h + 0..3
                quads[4 * h + 1] = _mm_unpackhi_epi16(pairs[h], pairs[2 + h]);      // of 8h + 4..7
                quads[4 * h + 2] = _mm_unpacklo_epi16(pairs[4 + h], pairs[6 + h]);  // bytes 4-7 of 8h + 0..3
                quads[4 * h + 3] = _mm_unpackhi_epi16(pairs[4 + h], pairs[6 + h]);  // of 8h + 4..7
            }
            auto* to = reinterpret_cast<__m128i*>(out + 8 * i);
            for (int h = 0; h < 2; ++h) {
                for (int q = 0; q < 2; ++q) {  // q: the first or second four elements of the eight
                    const __m128i low = quads[4 * h + q], high = quads[4 * h + 2 + q];
                    _mm_storeu_si128(to + 4 * h + 2 * q, _mm_unpacklo_epi32(low, high));
                    _mm_storeu_si128(to + 4 * h + 2 * q + 1, _mm_unpackhi_epi32(low, high));
                }
            }
        }
#endif
        for (; i < count; ++i) {
            std::uint64_t word = 0;
            for (std::size_t b = 0; b < 8; ++b) word |= static_cast<std::uint64_t>(planes[b * plane + i]) << (8 * b);
            std::memcpy(out + 8 * i, &word, 8);  // little-endian host: byte b is bits 8b
        }
        return;
    }
    for (std::size_t i = 0; i < count; ++i) {
        for (std::size_t b = 0; b < width; ++b) out[i * width + b] = planes[b * plane + i];
    }
}

// A deflate filter's zlib stream into exactly out.size() bytes, through libdeflate (about twice
// zlib's speed; one decompressor per thread, kept). Under a Fletcher-32 that held, the stream's
// own Adler-32 checks nothing more: the raw deflate data is inflated alone.
bool inflate_chunk(const std::uint8_t* data, std::size_t size, bool checked, std::vector<std::uint8_t>& out) {
    thread_local DeflateDecompressor decompressor(libdeflate_alloc_decompressor());
    if (!decompressor) return false;
    std::size_t produced = 0;
    if (!checked) {
        return libdeflate_zlib_decompress(decompressor.get(), data, size, out.data(), out.size(), &produced) == LIBDEFLATE_SUCCESS &&
               produced == out.size();
    }
    // Header: method 8 (deflate), a check value, no preset dictionary; trailer: 4 bytes.
    if (size < 6 || (data[0] & 0x0F) != 8 || (data[0] << 8 | data[1]) % 31 != 0 || (data[1] & 0x20) != 0) return false;
    return libdeflate_deflate_decompress(decompressor.get(), data + 2, size - 6, out.data(), out.size(), &produced) == LIBDEFLATE_SUCCESS &&
           produced == out.size();
}

}  // namespace

bool Dataset::read_chunks_directly(hid_t memory_type, void* out) const {
    return read_rows_directly(memory_type, 0, stored().dims.empty() ? 0 : stored().dims[0], out);
}

bool Dataset::read_rows_directly(hid_t memory_type, std::uint64_t first_row, std::uint64_t row_count, void* out) const {
    const std::uint16_t probe = 1;
    std::uint8_t first_byte;
    std::memcpy(&first_byte, &probe, 1);
    if (first_byte != 1) return false;  // the gather below assumes a little-endian host
    const Stored& s = stored();
    if (H5Tequal(s.type.id(), memory_type) <= 0) return false;
    const std::size_t element = s.element_bytes;
    const auto& dims = s.dims;
    const std::uint64_t width = s.width;
    const std::uint64_t rows_per_chunk = s.chunk_rows;  // chunks of whole rows only
    if (!s.in_pipeline_order || rows_per_chunk == 0 || dims.empty() || dims[0] == 0 || first_row > dims[0] ||
        row_count > dims[0] - first_row) {
        return false;
    }
    const bool shuffled = s.shuffled, deflated = s.deflated, summed = s.summed;
    const std::uint64_t chunk_bytes = rows_per_chunk * width * element;
    const std::uint64_t total_bytes = dims[0] * width * element;
    if (chunk_bytes > total_bytes + (std::uint64_t(1) << 20)) return false;  // a chunk far larger than the data
    // Kept from call to call, as HDF5 keeps its own buffers: freed, they would be faulted in
    // afresh by every read.
    thread_local std::vector<std::uint8_t> packed, inflated;
    if (shuffled || deflated) inflated.resize(static_cast<std::size_t>(chunk_bytes));
    auto* target = static_cast<std::uint8_t*>(out);
    const std::uint64_t end_row = first_row + row_count;
    for (std::uint64_t first = first_row / rows_per_chunk * rows_per_chunk; first < end_row; first += rows_per_chunk) {
        const hsize_t offset[2] = {first, 0};
        hsize_t size = 0;
        if (H5Dget_chunk_storage_size(handle_.id(), offset, &size) < 0) {
            H5Eclear2(H5E_DEFAULT);
            return false;
        }
        // What a chunk of these bytes can take: deflate adds a few bytes per 16 KiB at worst.
        if (size == 0 || size > chunk_bytes + chunk_bytes / 256 + 64 + (summed ? 4 : 0)) return false;
        packed.resize(static_cast<std::size_t>(size));
        std::uint32_t skipped = 0;
        if (H5Dread_chunk(handle_.id(), H5P_DEFAULT, offset, &skipped, packed.data()) < 0) {
            H5Eclear2(H5E_DEFAULT);
            return false;
        }
        if (skipped != 0) return false;
        std::size_t body = packed.size();
        if (summed) {
            if (body < 4) return false;
            body -= 4;
            const std::uint8_t* s = packed.data() + body;
            const std::uint32_t expected = static_cast<std::uint32_t>(s[0]) | static_cast<std::uint32_t>(s[1]) << 8 |
                                           static_cast<std::uint32_t>(s[2]) << 16 | static_cast<std::uint32_t>(s[3]) << 24;
            if (hdf5_fletcher32(packed.data(), body) != expected) return false;
        }
        // The rows of this chunk that were asked for: [lo, hi).
        const std::uint64_t lo = std::max(first, first_row), hi = std::min({first + rows_per_chunk, dims[0], end_row});
        const std::size_t skip = static_cast<std::size_t>((lo - first) * width), keep = static_cast<std::size_t>((hi - lo) * width);
        std::uint8_t* into = target + (lo - first_row) * width * element;
        const std::uint8_t* plain = packed.data();
        if (deflated) {
            if (!inflate_chunk(packed.data(), body, summed, inflated)) return false;
            plain = inflated.data();
        } else if (body != chunk_bytes) {
            return false;
        }
        if (shuffled) {
            // Element i of plane b is planes[b * plane + i]: the planes from element `skip` on.
            const std::size_t count = static_cast<std::size_t>(chunk_bytes / element);
            unshuffle(plain + skip, count, element, keep, into);
        } else {
            std::memcpy(into, plain + skip * element, keep * element);
        }
    }
    return true;
}

void Dataset::read_raw(hid_t memory_type, void* out) const {
    if (element_count() == 0) return;
    if (read_chunks_directly(memory_type, out)) return;
    check(H5Dread(handle_.id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), file_, path_,
          "cannot read the dataset (damaged data or checksum mismatch)");
}

void Dataset::check_rows(std::uint64_t first, std::uint64_t count) const {
    const auto& s = stored().dims;
    if (s.empty() || first > s[0] || count > s[0] - first) {
        fail(file_, path_, "rows " + std::to_string(first) + " + " + std::to_string(count) + " outside the dataset");
    }
}

void Dataset::read_rows_raw(hid_t memory_type, std::uint64_t first, std::uint64_t count, void* out) const {
    check_rows(first, count);
    const auto& s = stored().dims;
    if (count == 0) return;
    if (read_rows_directly(memory_type, first, count, out)) return;
    Handle space(check(H5Dget_space(handle_.id()), file_, path_, "cannot read the dataspace"), H5Sclose);
    const hsize_t start[2] = {first, 0};
    const hsize_t extent[2] = {count, s.size() == 2 ? s[1] : 1};
    const int rank = static_cast<int>(s.size());
    check(H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, start, nullptr, extent, nullptr), file_, path_,
          "cannot select rows");
    Handle memory(check(H5Screate_simple(rank, extent, nullptr), file_, path_, "cannot create a dataspace"), H5Sclose);
    check(H5Dread(handle_.id(), memory_type, memory.id(), space.id(), H5P_DEFAULT, out), file_, path_,
          "cannot read the dataset (damaged data or checksum mismatch)");
}

}  // namespace ptet::h5
