#pragma once
// Content digests: a 64-bit XXH3 hash (Debian's libxxhash-dev, used inline,
// nothing to link) of a text or of everything an HDF5 file holds.
//
// Checkpoints and prepared beds carry the digest of their contents as a root
// attribute and are verified on load: HDF5's own checksums (file format 1.8)
// cover its metadata only, and Fletcher32 covers only chunked datasets, so a
// changed number inside a contiguous dataset would otherwise load silently.
//
// The file digest visits every object in name order (H5Lvisit by name,
// increasing) and hashes, per dataset, its path, element type (class, size,
// sign), shape and stored bytes, and per attribute of every object (the root
// included), its owner, name, type and bytes. The attributes named in
// `skip_root_attributes` (the checksum itself, the completion marker) are
// left out. Bytes are read in the file's own type, so the digest is that of
// what is stored, the same on every machine.
#include <tellin/core/error.hpp>
#include <tellin/io/hdf5_file.hpp>

#include <tellin/io/xxh3.hpp>

#include <fmt/core.h>

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace tellin::io {

/// Incremental XXH3-64 over bytes, strings and numbers.
class digest {
public:
    digest() : state_(XXH3_createState(), &XXH3_freeState) {
        if (!state_ || XXH3_64bits_reset(state_.get()) == XXH_ERROR) throw error("digest: cannot set up XXH3");
    }
    digest& bytes(const void* data, std::size_t n) {
        if (n > 0) XXH3_64bits_update(state_.get(), data, n);
        return *this;
    }
    /// A string and its terminator, so that ("ab","c") and ("a","bc") differ.
    digest& text(std::string_view s) {
        bytes(s.data(), s.size());
        const char zero = 0;
        return bytes(&zero, 1);
    }
    template <class T>
    digest& number(const T& v) {
        static_assert(std::is_arithmetic_v<T>);
        return bytes(&v, sizeof v);
    }
    [[nodiscard]] std::uint64_t value() const { return XXH3_64bits_digest(state_.get()); }
    /// "xxh3-64:<16 hex digits>", the form stored in files.
    [[nodiscard]] std::string hex() const { return fmt::format("xxh3-64:{:016x}", value()); }

private:
    std::unique_ptr<XXH3_state_t, XXH_errorcode (*)(XXH3_state_t*)> state_;
};

/// "xxh3-64:<hex>" of a text (the run identities, the bed keys).
inline std::string digest_of_text(std::string_view s) { return digest().text(s).hex(); }

namespace detail {

inline void digest_attributes(digest& d, const hdf5_file& f, const std::string& object,
                              const std::set<std::string>& skip) {
    const hid_t obj = H5Oopen(f.id(), object.c_str(), H5P_DEFAULT);
    if (obj < 0) f.fail(fmt::format("cannot open '{}' to verify its contents", object));
    h5_handle owner(obj, H5Oclose);
    std::vector<std::string> names;
    auto collect = [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        return 0;
    };
    hsize_t idx = 0;
    if (H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &names) < 0)
        f.fail(fmt::format("cannot list the attributes of '{}'", object));
    for (const auto& name : names) {
        if (skip.count(name)) continue;
        h5_handle a = h5_attribute_handle(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
        h5_handle type = h5_type_handle(a ? H5Aget_type(a.get()) : H5I_INVALID_HID);
        h5_handle space = h5_dataspace_handle(a ? H5Aget_space(a.get()) : H5I_INVALID_HID);
        if (!a || !type || !space) f.fail(fmt::format("cannot open attribute '{}' of '{}'", name, object));
        const hssize_t n = H5Sget_simple_extent_npoints(space.get());
        const std::size_t size = H5Tget_size(type.get());
        std::vector<unsigned char> buf(std::size_t(std::max<hssize_t>(n, 0)) * size);
        if (!buf.empty() && H5Aread(a.get(), type.get(), buf.data()) < 0)
            f.fail(fmt::format("cannot read attribute '{}' of '{}'", name, object));
        d.text(object).text(name).number(int(H5Tget_class(type.get()))).number(std::uint64_t(size));
        d.bytes(buf.data(), buf.size());
    }
}

inline void digest_dataset(digest& d, const hdf5_file& f, const std::string& name) {
    h5_handle ds = f.open_dataset(name);
    h5_handle type = h5_type_handle(H5Dget_type(ds.get()));
    if (!type) f.fail(fmt::format("cannot read the type of dataset '{}'", name));
    const H5T_class_t cls = H5Tget_class(type.get());
    const std::size_t size = H5Tget_size(type.get());
    const int sign = cls == H5T_INTEGER ? int(H5Tget_sign(type.get())) : -1;
    const auto shape = f.dataset_dims(ds, name);
    d.text(name).number(int(cls)).number(std::uint64_t(size)).number(sign).number(std::uint64_t(shape.size()));
    std::uint64_t points = 1;
    for (auto s : shape) {
        d.number(std::uint64_t(s));
        points *= s;
    }
    std::vector<unsigned char> buf(std::size_t(points) * size);
    if (!buf.empty() && H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
        f.fail(fmt::format("cannot read dataset '{}' to verify it", name));
    d.bytes(buf.data(), buf.size());
}

}  // namespace detail

/// The digest of every dataset and attribute in `f` (see the header comment).
inline std::string content_digest(const hdf5_file& f, const std::set<std::string>& skip_root_attributes = {}) {
    digest d;
    detail::digest_attributes(d, f, "/", skip_root_attributes);
    std::vector<std::string> paths;
    auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        return 0;
    };
    if (H5Lvisit(f.id(), H5_INDEX_NAME, H5_ITER_INC, collect, &paths) < 0)
        f.fail("cannot list the objects to verify them");
    for (const auto& p : paths) {
        H5O_info_t info;
#if H5_VERSION_GE(1, 12, 0)
        const herr_t st = H5Oget_info_by_name3(f.id(), p.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT);
#else
        const herr_t st = H5Oget_info_by_name2(f.id(), p.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT);
#endif
        if (st < 0) f.fail(fmt::format("cannot inspect object '{}'", p));
        if (info.type == H5O_TYPE_DATASET)
            detail::digest_dataset(d, f, p);
        else
            d.text(p);  // a group: its name
        detail::digest_attributes(d, f, p, {});
    }
    return d.hex();
}

}  // namespace tellin::io
