#pragma once
// Thin RAII layer over the HDF5 C API, shared by checkpoints, snapshots and
// time series.
//
// - Every hid_t lives in an h5_handle that closes it in its destructor, so an
//   exception thrown half-way through a write leaks nothing.
// - HDF5's automatic error printing is switched off (per thread: the error
//   stack is per thread in thread-safe builds); every failing call becomes a
//   tellin::io_error naming the file, the object and HDF5's own innermost
//   reason ("truncated file: eof = ...").
// - Datasets: 1-D arrays of double / signed and unsigned integers of 1..8
//   bytes, N x 3 double arrays for std::vector<vec3>, scalars, and scalar or
//   string attributes. Reads check the stored type (class, size, sign) and
//   rank strictly: a checkpoint must come back bit for bit, never through a
//   silent narrowing conversion.
// - Object names are paths relative to the root ("particles/position"); the
//   writers create the intermediate groups.
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/io/file_bytes.hpp>

#include <hdf5.h>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <unistd.h>
#endif

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace tellin::io {

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class h5_handle {
public:
    using closer = herr_t (*)(hid_t);
    h5_handle() = default;
    h5_handle(hid_t id, closer close) : id_(id), close_(close) {}
    h5_handle(const h5_handle&) = delete;
    h5_handle& operator=(const h5_handle&) = delete;
    h5_handle(h5_handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
    h5_handle& operator=(h5_handle&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = std::exchange(o.id_, H5I_INVALID_HID);
            close_ = o.close_;
        }
        return *this;
    }
    ~h5_handle() { reset(); }

    [[nodiscard]] hid_t get() const { return id_; }
    [[nodiscard]] bool valid() const { return id_ >= 0; }
    explicit operator bool() const { return valid(); }
    /// Close now and return HDF5's status (destructors cannot report it).
    herr_t reset() {
        herr_t s = 0;
        if (id_ >= 0 && close_) s = close_(id_);
        id_ = H5I_INVALID_HID;
        return s;
    }

private:
    hid_t id_ = H5I_INVALID_HID;
    closer close_ = nullptr;
};

inline h5_handle h5_file_handle(hid_t id) { return {id, H5Fclose}; }
inline h5_handle h5_group_handle(hid_t id) { return {id, H5Gclose}; }
inline h5_handle h5_dataset_handle(hid_t id) { return {id, H5Dclose}; }
inline h5_handle h5_dataspace_handle(hid_t id) { return {id, H5Sclose}; }
inline h5_handle h5_attribute_handle(hid_t id) { return {id, H5Aclose}; }
inline h5_handle h5_type_handle(hid_t id) { return {id, H5Tclose}; }
inline h5_handle h5_plist_handle(hid_t id) { return {id, H5Pclose}; }

namespace detail {

/// Turn off HDF5's printing of error stacks to stderr for this thread; we
/// report errors ourselves.
inline void quiet_hdf5() {
    thread_local bool done = false;
    if (!done) {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        done = true;
    }
}

/// The most specific message on the current HDF5 error stack ("" if none).
/// Must be called right after the failing call: the next API call clears it.
inline std::string hdf5_reason() {
    std::string deepest;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_DOWNWARD,
        [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
            if (e && e->desc && *e->desc) *static_cast<std::string*>(out) = e->desc;
            return 0;
        },
        &deepest);
    return deepest;
}

}  // namespace detail
}  // namespace tellin::io

// HDF5's own metadata checksum (Jenkins' lookup3), exported by libhdf5 since
// 1.8.7 but declared only in its private headers.
extern "C" uint32_t H5_checksum_metadata(const void* data, size_t len, uint32_t initval);

namespace tellin::io {
namespace detail {

/// H5Fget_file_image (HDF5 1.10) clears the "open for writing" flag in the
/// image's version 2/3 superblock but keeps the checksum computed with the
/// flag set, so the image would not open ("incorrect metadata checksum").
/// Recompute it over the superblock (12 bytes + 4 addresses) as HDF5 does.
inline void fix_superblock_checksum(std::vector<unsigned char>& image) {
    if (image.size() < 12) return;
    const int version = image[8];
    if (version != 2 && version != 3) return;  // versions 0 and 1 have no checksum
    const std::size_t covered = 12 + 4 * std::size_t(image[9]);
    if (image.size() < covered + 4) return;
    const std::uint32_t sum = H5_checksum_metadata(image.data(), covered, 0);
    for (std::size_t k = 0; k < 4; ++k)
        image[covered + k] = static_cast<unsigned char>(sum >> (8 * k));  // little-endian
}

/// Write `n` bytes to `path` (created or truncated), every call checked: a
/// full disk or an I/O error is an io_error naming the file and the reason.
inline void write_file(const std::string& path, const void* data, std::size_t n) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw io_error(fmt::format("cannot create '{}': {}", path, std::strerror(errno)));
    const std::size_t written = std::fwrite(data, 1, n, f);
    int err = written == n ? 0 : errno;
    if (std::fflush(f) != 0 && err == 0) err = errno;
    if (std::fclose(f) != 0 && err == 0) err = errno;
    if (written != n || err != 0)
        throw io_error(fmt::format("cannot write '{}' ({} of {} bytes written): {}", path, written, n,
                                   std::strerror(err != 0 ? err : EIO)));
}

template <class T>
inline constexpr bool is_h5_integer_v = std::is_integral_v<T> && !std::is_same_v<T, bool>;

/// The HDF5 memory type of a C++ scalar type.
template <class T>
hid_t native_type() {
    if constexpr (std::is_same_v<T, double>)
        return H5T_NATIVE_DOUBLE;
    else if constexpr (std::is_same_v<T, float>)
        return H5T_NATIVE_FLOAT;
    else if constexpr (std::is_same_v<T, bool>)
        return H5T_NATIVE_UINT8;  // stored as 0/1
    else if constexpr (is_h5_integer_v<T>) {
        constexpr bool s = std::is_signed_v<T>;
        if constexpr (sizeof(T) == 1)
            return s ? H5T_NATIVE_INT8 : H5T_NATIVE_UINT8;
        else if constexpr (sizeof(T) == 2)
            return s ? H5T_NATIVE_INT16 : H5T_NATIVE_UINT16;
        else if constexpr (sizeof(T) == 4)
            return s ? H5T_NATIVE_INT32 : H5T_NATIVE_UINT32;
        else {
            static_assert(sizeof(T) == 8, "tellin::io: unsupported integer size");
            return s ? H5T_NATIVE_INT64 : H5T_NATIVE_UINT64;
        }
    } else
        static_assert(sizeof(T) == 0, "tellin::io: unsupported HDF5 element type");
}

/// Human-readable element type, for error messages.
template <class T>
std::string type_name() {
    if constexpr (std::is_same_v<T, double>)
        return "float64";
    else if constexpr (std::is_same_v<T, float>)
        return "float32";
    else if constexpr (std::is_same_v<T, bool>)
        return "bool (uint8)";
    else
        return fmt::format("{}int{}", std::is_signed_v<T> ? "" : "u", 8 * sizeof(T));
}

/// Element type of a stored array: vec3 is stored as rows of 3 doubles.
template <class T>
struct element {
    using scalar = T;
    static constexpr int columns = 0;  // 1-D
};
template <>
struct element<vec3> {
    using scalar = real;
    static constexpr int columns = 3;  // N x 3
};
// std::vector<vec3> must be one contiguous block of doubles, x y z x y z ...
static_assert(sizeof(vec3) == 3 * sizeof(real), "vec3 must be 3 packed doubles for HDF5 I/O");

}  // namespace detail

enum class open_mode { read, read_write };

/// An open HDF5 file. Object and attribute operations throw io_error naming
/// the file, the object and the reason.
class hdf5_file {
public:
    hdf5_file() = default;

    /// File creation properties: no object times, the root group's included
    /// (see untimed).
    static h5_handle untimed_file_plist() {
        const hid_t p = H5Pcreate(H5P_FILE_CREATE);
        if (p < 0 || H5Pset_obj_track_times(p, false) < 0)
            throw io_error("cannot make an HDF5 file creation property list");
        return h5_plist_handle(p);
    }

    /// Create (truncating any existing file).
    static hdf5_file create(const std::string& path) {
        detail::quiet_hdf5();
        h5_handle fapl = access_plist(path);
        // The HDF5 1.8 file format: its metadata carries checksums (corrupt
        // checkpoints are refused instead of misread), and every reader
        // since 2008 opens it (MATLAB, h5py, ParaView).
        H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
        const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, untimed_file_plist().get(), fapl.get());
        if (id < 0) throw io_error(fmt::format("cannot create HDF5 file '{}'{}", path, reason_suffix()));
        return hdf5_file(path, h5_file_handle(id));
    }

    /// Create a file that HDF5 builds in memory (the core driver, no backing
    /// store) and that close() writes to `path` in one checked write. For
    /// whole-file outputs (checkpoints, snapshots, series), always written
    /// to a temporary file and renamed: HDF5 itself never writes to the
    /// disk, so a full disk is one clear io_error. (When HDF5 1.10's own
    /// writes fail, its file stays half-closed and the library crashes at
    /// exit, in H5F__close_cb.) Until close(), nothing is on disk.
    static hdf5_file create_in_memory(const std::string& path) {
        detail::quiet_hdf5();
        h5_handle fapl = access_plist(path);
        H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
        if (H5Pset_fapl_core(fapl.get(), std::size_t(1) << 20, /*backing_store=*/0) < 0)
            throw io_error(fmt::format("cannot set up an in-memory HDF5 file for '{}'{}", path, reason_suffix()));
        // The core driver needs a name; any name unique to this file will do.
        const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, untimed_file_plist().get(), fapl.get());
        if (id < 0) throw io_error(fmt::format("cannot create HDF5 file '{}'{}", path, reason_suffix()));
        hdf5_file f(path, h5_file_handle(id));
        f.in_memory_ = true;
        return f;
    }

    /// Open an existing file. Fails (io_error) if it is missing or is not a
    /// readable HDF5 file (e.g. truncated by a crash).
    static hdf5_file open(const std::string& path, open_mode mode = open_mode::read) {
        std::string why;
        hdf5_file f = try_open(path, mode, &why);
        if (!f.is_open()) throw io_error(fmt::format("cannot open '{}' as an HDF5 file: {}", path, why));
        return f;
    }

    /// Like open(), but a failure returns a closed file and, in `why`,
    /// HDF5's reason ("file signature not found", "truncated file: ...").
    static hdf5_file try_open(const std::string& path, open_mode mode, std::string* why = nullptr) {
        detail::quiet_hdf5();
        h5_handle fapl = access_plist(path);
        const hid_t id = H5Fopen(path.c_str(), mode == open_mode::read ? H5F_ACC_RDONLY : H5F_ACC_RDWR, fapl.get());
        if (id < 0) {
            if (why) {
                *why = detail::hdf5_reason();
                if (why->empty()) *why = "unknown HDF5 error";
            }
            return {};
        }
        return hdf5_file(path, h5_file_handle(id));
    }

    [[nodiscard]] const std::string& path() const { return path_; }
    [[nodiscard]] hid_t id() const { return file_.get(); }
    [[nodiscard]] bool is_open() const { return file_.valid(); }

    /// Write buffered data to disk.
    void flush() {
        if (H5Fflush(id(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush");
    }
    /// Close, reporting failures (the destructor closes silently). With the
    /// strong close degree this also closes any object still open. A file
    /// made by create_in_memory is written to its path here.
    void close() {
        if (!file_.valid()) return;
        if (in_memory_) {
            std::vector<unsigned char> image;
            if (H5Fflush(id(), H5F_SCOPE_GLOBAL) >= 0) {
                const ssize_t n = H5Fget_file_image(id(), nullptr, 0);
                if (n > 0) {
                    image.resize(std::size_t(n));
                    if (H5Fget_file_image(id(), image.data(), image.size()) != n) image.clear();
                }
            }
            file_.reset();  // in memory: cannot fail for want of disk
            if (image.empty()) throw io_error(fmt::format("HDF5 file '{}': cannot build its image in memory", path_));
            detail::fix_superblock_checksum(image);
            const std::string trailer = byte_trailer(image.data(), image.size());  // io/file_bytes.hpp
            image.insert(image.end(), trailer.begin(), trailer.end());
            detail::write_file(path_, image.data(), image.size());
            // The image must open as a file: a check of the above, and of
            // what reached the disk.
            detail::quiet_hdf5();
            h5_handle check = h5_file_handle(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
            if (!check) fail("the file written from its in-memory image does not open");
            return;
        }
        if (file_.reset() < 0) fail("cannot close (data may be incomplete)");
    }

    // ---- structure -----------------------------------------------------
    /// True if the object (group or dataset) at `name` exists.
    [[nodiscard]] bool exists(const std::string& name) const {
        // H5Lexists fails rather than answering false when an intermediate
        // group is missing, so walk the path one component at a time.
        std::string prefix;
        for (const auto& part : split(name)) {
            prefix += (prefix.empty() ? "" : "/") + part;
            const htri_t e = H5Lexists(id(), prefix.c_str(), H5P_DEFAULT);
            if (e < 0) fail(fmt::format("cannot look up '{}'", prefix));
            if (e == 0) return false;
        }
        return true;
    }

    /// Open the group at `path`, creating it and its parents as needed.
    h5_handle require_group(const std::string& path) {
        std::string prefix;
        h5_handle g = h5_group_handle(H5Gopen2(id(), "/", H5P_DEFAULT));
        for (const auto& part : split(path)) {
            prefix += (prefix.empty() ? "" : "/") + part;
            const htri_t e = H5Lexists(id(), prefix.c_str(), H5P_DEFAULT);
            if (e < 0) fail(fmt::format("cannot look up group '{}'", prefix));
            const hid_t gid =
                e > 0 ? H5Gopen2(id(), prefix.c_str(), H5P_DEFAULT)
                      : H5Gcreate2(id(), prefix.c_str(), H5P_DEFAULT, untimed(H5P_GROUP_CREATE).get(), H5P_DEFAULT);
            if (gid < 0) fail(fmt::format("cannot create or open group '{}'", prefix));
            g = h5_group_handle(gid);
        }
        return g;
    }

    /// Shape of the dataset `name`.
    [[nodiscard]] std::vector<hsize_t> dims(const std::string& name) const {
        h5_handle d = open_dataset(name);
        return dataset_dims(d, name);
    }

    // ---- arrays --------------------------------------------------------
    /// Write a 1-D dataset (N x 3 for vec3), replacing any existing one.
    template <class T>
    void write(const std::string& name, const std::vector<T>& v) {
        using E = detail::element<T>;
        using S = typename E::scalar;
        std::array<hsize_t, 2> shape{hsize_t(v.size()), hsize_t(3)};
        h5_handle space = h5_dataspace_handle(H5Screate_simple(E::columns ? 2 : 1, shape.data(), nullptr));
        if (!space) fail(fmt::format("cannot create a dataspace for '{}'", name));
        h5_handle d = create_dataset(name, detail::native_type<S>(), space.get());
        if (!v.empty() && H5Dwrite(d.get(), detail::native_type<S>(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                   reinterpret_cast<const S*>(v.data())) < 0)
            fail(fmt::format("cannot write dataset '{}'", name));
    }

    /// Read a 1-D dataset (N x 3 for vec3) into v, resized to the stored size.
    template <class T>
    void read(const std::string& name, std::vector<T>& v) const {
        using E = detail::element<T>;
        using S = typename E::scalar;
        h5_handle d = open_dataset(name);
        check_type<S>(d, name);
        const auto shape = dataset_dims(d, name);
        const bool ok = E::columns ? (shape.size() == 2 && shape[1] == hsize_t(E::columns)) : shape.size() == 1;
        if (!ok)
            fail(fmt::format("dataset '{}' has shape {}, expected {}", name, shape_string(shape),
                             E::columns ? "N x 3" : "N (1-D)"));
        v.resize(std::size_t(shape[0]));
        if (!v.empty() && H5Dread(d.get(), detail::native_type<S>(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                  reinterpret_cast<S*>(v.data())) < 0)
            fail(fmt::format("cannot read dataset '{}'", name));
    }
    template <class T>
    [[nodiscard]] std::vector<T> read(const std::string& name) const {
        std::vector<T> v;
        read(name, v);
        return v;
    }

    // ---- scalars -------------------------------------------------------
    /// Write a scalar dataset (rank 0), replacing any existing one.
    template <class T>
    void write_scalar(const std::string& name, const T& value) {
        h5_handle space = h5_dataspace_handle(H5Screate(H5S_SCALAR));
        h5_handle d = create_dataset(name, detail::native_type<T>(), space.get());
        const auto stored = to_stored(value);
        if (H5Dwrite(d.get(), detail::native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &stored) < 0)
            fail(fmt::format("cannot write scalar '{}'", name));
    }
    template <class T>
    [[nodiscard]] T read_scalar(const std::string& name) const {
        h5_handle d = open_dataset(name);
        check_type<T>(d, name);
        h5_handle space = h5_dataspace_handle(H5Dget_space(d.get()));
        if (H5Sget_simple_extent_type(space.get()) != H5S_SCALAR && H5Sget_simple_extent_npoints(space.get()) != 1)
            fail(fmt::format("dataset '{}' is not a scalar", name));
        decltype(to_stored(T{})) stored{};
        if (H5Dread(d.get(), detail::native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &stored) < 0)
            fail(fmt::format("cannot read scalar '{}'", name));
        return from_stored<T>(stored);
    }

    // ---- attributes ----------------------------------------------------
    /// Attach a scalar or string attribute to the object at `object`
    /// ("/" or "" for the file root), replacing any existing one.
    template <class T>
    void write_attribute(const std::string& object, const std::string& attr, const T& value) {
        h5_handle obj = open_object(object);
        const htri_t e = H5Aexists(obj.get(), attr.c_str());
        if (e < 0 || (e > 0 && H5Adelete(obj.get(), attr.c_str()) < 0))
            fail(fmt::format("cannot replace attribute '{}' of '{}'", attr, object_name(object)));
        h5_handle space = h5_dataspace_handle(H5Screate(H5S_SCALAR));
        if constexpr (std::is_convertible_v<const T&, std::string>) {
            const std::string s = value;
            h5_handle type = string_type(s.size());
            h5_handle a = h5_attribute_handle(
                H5Acreate2(obj.get(), attr.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
            // An empty string still needs one byte of storage.
            if (!a || H5Awrite(a.get(), type.get(), s.empty() ? "" : s.c_str()) < 0)
                fail(fmt::format("cannot write attribute '{}' of '{}'", attr, object_name(object)));
        } else {
            h5_handle a = h5_attribute_handle(
                H5Acreate2(obj.get(), attr.c_str(), detail::native_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
            const auto stored = to_stored(value);
            if (!a || H5Awrite(a.get(), detail::native_type<T>(), &stored) < 0)
                fail(fmt::format("cannot write attribute '{}' of '{}'", attr, object_name(object)));
        }
    }

    [[nodiscard]] bool has_attribute(const std::string& object, const std::string& attr) const {
        h5_handle obj = open_object(object);
        const htri_t e = H5Aexists(obj.get(), attr.c_str());
        if (e < 0) fail(fmt::format("cannot look up attribute '{}' of '{}'", attr, object_name(object)));
        return e > 0;
    }

    /// Read a scalar or std::string attribute; a missing one is an io_error.
    template <class T>
    [[nodiscard]] T read_attribute(const std::string& object, const std::string& attr) const {
        h5_handle obj = open_object(object);
        h5_handle a = h5_attribute_handle(H5Aopen(obj.get(), attr.c_str(), H5P_DEFAULT));
        if (!a) fail(fmt::format("missing attribute '{}' of '{}'", attr, object_name(object)));
        h5_handle ftype = h5_type_handle(H5Aget_type(a.get()));
        if constexpr (std::is_same_v<T, std::string>) {
            if (H5Tget_class(ftype.get()) != H5T_STRING || H5Tis_variable_str(ftype.get()) > 0)
                fail(fmt::format("attribute '{}' of '{}' is not a fixed-length string", attr, object_name(object)));
            const std::size_t n = H5Tget_size(ftype.get());
            h5_handle mtype = string_type(n);
            std::string s(n, '\0');
            if (H5Aread(a.get(), mtype.get(), s.data()) < 0)
                fail(fmt::format("cannot read attribute '{}' of '{}'", attr, object_name(object)));
            s.resize(s.find('\0') == std::string::npos ? n : s.find('\0'));
            return s;
        } else {
            if (!same_type<T>(ftype.get()))
                fail(fmt::format("attribute '{}' of '{}' is not of type {}", attr, object_name(object),
                                 detail::type_name<T>()));
            decltype(to_stored(T{})) stored{};
            if (H5Aread(a.get(), detail::native_type<T>(), &stored) < 0)
                fail(fmt::format("cannot read attribute '{}' of '{}'", attr, object_name(object)));
            return from_stored<T>(stored);
        }
    }

    /// A 1-D array of strings as one attribute (fixed-length, null-padded:
    /// h5py and h5dump read it as a list of names).
    void write_string_list_attribute(const std::string& object, const std::string& attr,
                                     const std::vector<std::string>& values) {
        h5_handle obj = open_object(object);
        const htri_t e = H5Aexists(obj.get(), attr.c_str());
        if (e < 0 || (e > 0 && H5Adelete(obj.get(), attr.c_str()) < 0))
            fail(fmt::format("cannot replace attribute '{}' of '{}'", attr, object_name(object)));
        std::size_t len = 1;
        for (const auto& v : values) len = std::max(len, v.size());
        std::string buf(len * values.size(), '\0');
        for (std::size_t k = 0; k < values.size(); ++k) buf.replace(k * len, values[k].size(), values[k]);
        const hsize_t n = values.size();
        h5_handle space = h5_dataspace_handle(H5Screate_simple(1, &n, nullptr));
        h5_handle type = string_type(len);
        h5_handle a =
            h5_attribute_handle(H5Acreate2(obj.get(), attr.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
        if (!a || (n > 0 && H5Awrite(a.get(), type.get(), buf.data()) < 0))
            fail(fmt::format("cannot write attribute '{}' of '{}'", attr, object_name(object)));
    }

    [[nodiscard]] std::vector<std::string> read_string_list_attribute(const std::string& object,
                                                                      const std::string& attr) const {
        h5_handle obj = open_object(object);
        h5_handle a = h5_attribute_handle(H5Aopen(obj.get(), attr.c_str(), H5P_DEFAULT));
        if (!a) fail(fmt::format("missing attribute '{}' of '{}'", attr, object_name(object)));
        h5_handle ftype = h5_type_handle(H5Aget_type(a.get()));
        if (H5Tget_class(ftype.get()) != H5T_STRING || H5Tis_variable_str(ftype.get()) > 0)
            fail(fmt::format("attribute '{}' of '{}' is not a fixed-length string array", attr, object_name(object)));
        const std::size_t len = H5Tget_size(ftype.get());
        h5_handle space = h5_dataspace_handle(H5Aget_space(a.get()));
        const hssize_t n = H5Sget_simple_extent_npoints(space.get());
        if (n < 0) fail(fmt::format("cannot read the size of attribute '{}' of '{}'", attr, object_name(object)));
        std::string buf(len * std::size_t(n), '\0');
        h5_handle mtype = string_type(len);
        if (n > 0 && H5Aread(a.get(), mtype.get(), buf.data()) < 0)
            fail(fmt::format("cannot read attribute '{}' of '{}'", attr, object_name(object)));
        std::vector<std::string> out;
        for (std::size_t k = 0; k < std::size_t(n); ++k) {
            std::string s = buf.substr(k * len, len);
            s.resize(std::min(s.find('\0'), s.size()));
            out.push_back(std::move(s));
        }
        return out;
    }

    // ---- low level, for extendable datasets (time series) ----------------
    /// Open an existing dataset; io_error naming it if it is missing.
    [[nodiscard]] h5_handle open_dataset(const std::string& name) const {
        if (!exists(name)) fail(fmt::format("missing dataset '{}'", name));
        const hid_t d = H5Dopen2(id(), name.c_str(), H5P_DEFAULT);
        if (d < 0) fail(fmt::format("cannot open dataset '{}'", name));
        return h5_dataset_handle(d);
    }

    /// Create dataset `name` of `type` over `space` with creation plist
    /// `dcpl`, creating parent groups and replacing any existing dataset.
    h5_handle create_dataset(const std::string& name, hid_t type, hid_t space, hid_t dcpl = H5P_DEFAULT) {
        const auto slash = name.rfind('/');
        if (slash != std::string::npos) require_group(name.substr(0, slash));
        if (exists(name) && H5Ldelete(id(), name.c_str(), H5P_DEFAULT) < 0)
            fail(fmt::format("cannot replace dataset '{}'", name));
        const h5_handle plist = untimed(H5P_DATASET_CREATE, dcpl);
        const hid_t d = H5Dcreate2(id(), name.c_str(), type, space, H5P_DEFAULT, plist.get(), H5P_DEFAULT);
        if (d < 0) fail(fmt::format("cannot create dataset '{}'", name));
        return h5_dataset_handle(d);
    }

    /// A creation property list (a copy of `base` if given) that stores no
    /// object times, so that the same data always gives the same bytes
    /// (outputs compare with cmp and digest like the state they hold).
    h5_handle untimed(hid_t plist_class, hid_t base = H5P_DEFAULT) const {
        const hid_t p = base == H5P_DEFAULT ? H5Pcreate(plist_class) : H5Pcopy(base);
        if (p < 0 || H5Pset_obj_track_times(p, false) < 0) fail("cannot make an object creation property list");
        return h5_plist_handle(p);
    }

    [[nodiscard]] std::vector<hsize_t> dataset_dims(const h5_handle& d, const std::string& name) const {
        h5_handle space = h5_dataspace_handle(H5Dget_space(d.get()));
        const int rank = space ? H5Sget_simple_extent_ndims(space.get()) : -1;
        if (rank < 0) fail(fmt::format("cannot read the shape of dataset '{}'", name));
        std::vector<hsize_t> shape(static_cast<std::size_t>(rank));
        if (rank > 0) H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
        return shape;
    }

    /// Throw unless dataset `d` stores elements of exactly type T.
    template <class T>
    void check_type(const h5_handle& d, const std::string& name) const {
        h5_handle t = h5_type_handle(H5Dget_type(d.get()));
        if (!t || !same_type<T>(t.get()))
            fail(fmt::format("dataset '{}' does not hold {} values", name, detail::type_name<T>()));
    }

    /// Throw io_error "HDF5 file '<path>': <what> (HDF5: <reason>)".
    [[noreturn]] void fail(const std::string& what) const {
        throw io_error(fmt::format("HDF5 file '{}': {}{}", path_, what, reason_suffix()));
    }

private:
    hdf5_file(std::string path, h5_handle f) : path_(std::move(path)), file_(std::move(f)) {}

    static h5_handle access_plist(const std::string& path) {
        h5_handle fapl = h5_plist_handle(H5Pcreate(H5P_FILE_ACCESS));
        if (!fapl) throw io_error(fmt::format("cannot set up HDF5 access to '{}'", path));
        // Strong close: closing the file closes every object still open and
        // flushes, so a file is complete on disk when close() returns (the
        // atomic rename relies on it).
        H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
#if H5_VERSION_GE(1, 10, 7)
        // Keep HDF5's file locking, but do not fail on file systems that do
        // not support it (NFS, Lustre), where it would abort every open.
        H5Pset_file_locking(fapl.get(), true, true);
#endif
        return fapl;
    }

    static std::string reason_suffix() {
        const std::string r = detail::hdf5_reason();
        return r.empty() ? std::string() : " (HDF5: " + r + ")";
    }

    static std::vector<std::string> split(const std::string& path) {
        std::vector<std::string> parts;
        std::size_t b = 0;
        while (b <= path.size()) {
            const std::size_t e = std::min(path.find('/', b), path.size());
            if (e > b) parts.push_back(path.substr(b, e - b));
            b = e + 1;
        }
        return parts;
    }

    static std::string shape_string(const std::vector<hsize_t>& s) {
        if (s.empty()) return "scalar";
        std::string out;
        for (std::size_t k = 0; k < s.size(); ++k) out += (k ? " x " : "") + std::to_string(s[k]);
        return out;
    }

    static std::string object_name(const std::string& object) { return object.empty() ? "/" : object; }

    [[nodiscard]] h5_handle open_object(const std::string& object) const {
        const std::string p = object.empty() ? "/" : object;
        if (p != "/" && !exists(p)) fail(fmt::format("missing object '{}'", p));
        const hid_t o = H5Oopen(id(), p.c_str(), H5P_DEFAULT);
        if (o < 0) fail(fmt::format("cannot open object '{}'", p));
        return {o, H5Oclose};
    }

    static h5_handle string_type(std::size_t n) {
        h5_handle t = h5_type_handle(H5Tcopy(H5T_C_S1));
        H5Tset_size(t.get(), std::max<std::size_t>(n, 1));
        H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
        return t;
    }

    template <class T>
    static bool same_type(hid_t t) {
        const H5T_class_t c = H5Tget_class(t);
        if constexpr (std::is_floating_point_v<T>)
            return c == H5T_FLOAT && H5Tget_size(t) == sizeof(T);
        else {
            using U = std::conditional_t<std::is_same_v<T, bool>, std::uint8_t, T>;
            const H5T_sign_t want = std::is_signed_v<U> ? H5T_SGN_2 : H5T_SGN_NONE;
            return c == H5T_INTEGER && H5Tget_size(t) == sizeof(U) && H5Tget_sign(t) == want;
        }
    }

    // bool has no fixed size in C++: it travels as a uint8 0/1.
    template <class T>
    static auto to_stored(const T& v) {
        if constexpr (std::is_same_v<T, bool>)
            return std::uint8_t(v ? 1 : 0);
        else
            return v;
    }
    template <class T, class S>
    static T from_stored(const S& s) {
        if constexpr (std::is_same_v<T, bool>)
            return s != 0;
        else
            return s;
    }

    std::string path_;
    h5_handle file_;
    bool in_memory_ = false;
};

namespace detail {

/// Write-then-rename: the output is written to `path + ".tmp"` and renamed
/// over `path` by commit(). rename() within one directory is atomic on
/// POSIX, so a reader (or a restarted run) sees either the previous complete
/// file or the new complete file, never a half-written one. If the writer
/// throws, the destructor removes the temporary file.
class atomic_output {
public:
    explicit atomic_output(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
        // The rename would replace whatever `path` names: a device (/dev/full),
        // a fifo or a folder is an error, not an output.
        std::error_code ec;
        const auto st = std::filesystem::status(path_, ec);
        if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
            throw io_error(
                fmt::format("output '{}' exists and is not a regular file ({}); tellin writes an output "
                            "whole and renames it over its path, which would replace it: give another path",
                            path_, kind_of(st.type())));
        // A leftover from a writer that died: it is garbage by construction.
        std::remove(tmp_.c_str());
    }
    atomic_output(const atomic_output&) = delete;
    atomic_output& operator=(const atomic_output&) = delete;
    ~atomic_output() {
        if (!committed_) std::remove(tmp_.c_str());
    }

    [[nodiscard]] const std::string& temp_path() const { return tmp_; }
    [[nodiscard]] const std::string& path() const { return path_; }

    /// Rename the finished temporary file over the target. With `durable`,
    /// fsync the data first and the directory after, so that the new file
    /// also survives a power loss (not only a crash of the process).
    void commit(bool durable) {
        if (durable) sync_path(tmp_, false);
        if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
            throw io_error(fmt::format("cannot rename '{}' to '{}': {}", tmp_, path_, std::strerror(errno)));
        committed_ = true;
        if (durable) sync_path(parent_dir(path_), true);
    }

private:
    static const char* kind_of(std::filesystem::file_type t) {
        using ft = std::filesystem::file_type;
        return t == ft::directory                     ? "a directory"
               : t == ft::character || t == ft::block ? "a device"
               : t == ft::fifo                        ? "a fifo"
               : t == ft::socket                      ? "a socket"
                                                      : "not a plain file";
    }
    static std::string parent_dir(const std::string& p) {
        const auto d = std::filesystem::path(p).parent_path();
        return d.empty() ? std::string(".") : d.string();
    }
    // Directory syncs are best effort: some file systems refuse them.
    static void sync_path([[maybe_unused]] const std::string& p, [[maybe_unused]] bool directory) {
#if defined(__unix__) || defined(__APPLE__)
        const int fd = ::open(p.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
        if (fd < 0) {
            if (directory) return;
            throw io_error(fmt::format("cannot open '{}' to sync it: {}", p, std::strerror(errno)));
        }
        const int rc = ::fsync(fd);
        const int err = errno;
        ::close(fd);
        if (rc != 0 && !directory) throw io_error(fmt::format("cannot sync '{}' to disk: {}", p, std::strerror(err)));
#endif
    }

    std::string path_, tmp_;
    bool committed_ = false;
};

}  // namespace detail

}  // namespace tellin::io
