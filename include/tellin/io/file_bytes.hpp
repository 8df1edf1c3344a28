#pragma once
// A digest of a file's bytes, kept after its end, checked before any library
// parses the file.
//
// Every whole-file HDF5 output of tellin (checkpoints, prepared beds,
// snapshots, series, probes; hdf5_file::create_in_memory) ends in a trailer
// of 60 bytes past HDF5's end of file, which HDF5, h5py and ParaView ignore:
//
//     "\ntellin-bytes xxh3-64:<16 hex digits> <size, 20 digits>\n"
//
// the XXH3-64 of every byte before it and their count. A reader verifies it
// before HDF5 opens the file (check_file_bytes): a changed or damaged byte
// anywhere is refused with the file named, where HDF5 itself might walk a
// corrupt structure and crash. A file without a trailer is one written
// before trailers existed (its HDF5 end of file is its size) or a foreign
// one; a tellin file whose size is not its HDF5 end of file and that has no
// readable trailer has been damaged or cut, and is refused too.
#include <tellin/core/error.hpp>
#include <tellin/io/xxh3.hpp>

#include <fmt/core.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace tellin::io {

inline constexpr std::string_view byte_trailer_magic = "\ntellin-bytes xxh3-64:";
inline constexpr std::size_t byte_trailer_size = byte_trailer_magic.size() + 16 + 1 + 20 + 1;

namespace detail {
using xxh3_state = std::unique_ptr<XXH3_state_t, XXH_errorcode (*)(XXH3_state_t*)>;
inline xxh3_state new_xxh3() {
    xxh3_state st(XXH3_createState(), &XXH3_freeState);
    if (!st || XXH3_64bits_reset(st.get()) == XXH_ERROR) throw error("file bytes: cannot set up XXH3");
    return st;
}
}  // namespace detail

/// The trailer of `n` bytes at `data`.
inline std::string byte_trailer(const void* data, std::size_t n) {
    const auto st = detail::new_xxh3();
    XXH3_64bits_update(st.get(), data, n);
    std::string t = fmt::format("{}{:016x} {:020}\n", byte_trailer_magic, XXH3_64bits_digest(st.get()), n);
    if (t.size() != byte_trailer_size) throw error("byte trailer: wrong length");
    return t;
}

/// What check_file_bytes found.
struct file_bytes {
    bool has_trailer = false;  // false: a file without one (older, or not tellin's)
    std::string digest;        // "xxh3-64:<hex>" of the bytes before the trailer
    std::uint64_t size = 0;    // their count
};

namespace detail {

struct closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

/// HDF5's end-of-file address in a version 2/3 superblock at offset 0 (the
/// layout tellin writes, libver 1.8), or 0 if the file does not start with one.
inline std::uint64_t hdf5_end_of_file(const unsigned char* head, std::size_t n) {
    static constexpr unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    if (n < 36 || std::memcmp(head, signature, 8) != 0 || (head[8] != 2 && head[8] != 3) || head[9] != 8) return 0;
    std::uint64_t base = 0, eof = 0;
    for (int k = 7; k >= 0; --k) {
        base = (base << 8) | head[12 + k];
        eof = (eof << 8) | head[28 + k];
    }
    return base + eof;
}

}  // namespace detail

/// Verify `path`'s trailer against its bytes; `what` names the file in the
/// error ("checkpoint", "prepared bed"). Throws io_error if the bytes differ
/// from their trailer, or the file is a tellin HDF5 file that lost its trailer.
inline file_bytes check_file_bytes(const std::string& path, const std::string& what) {
    std::unique_ptr<std::FILE, detail::closer> f(std::fopen(path.c_str(), "rb"));
    if (!f) throw io_error(fmt::format("cannot read {} '{}': {}", what, path, std::strerror(errno)));
    if (std::fseek(f.get(), 0, SEEK_END) != 0) throw io_error(fmt::format("cannot seek in {} '{}'", what, path));
    const long end = std::ftell(f.get());
    if (end < 0) throw io_error(fmt::format("cannot seek in {} '{}'", what, path));
    const auto size = std::uint64_t(end);
    file_bytes out;
    std::string trailer(byte_trailer_size, '\0');
    bool parsed = false;
    if (size >= byte_trailer_size) {
        std::fseek(f.get(), long(size - byte_trailer_size), SEEK_SET);
        parsed = std::fread(trailer.data(), 1, trailer.size(), f.get()) == trailer.size() &&
                 std::string_view(trailer).substr(0, byte_trailer_magic.size()) == byte_trailer_magic &&
                 trailer.back() == '\n';
    }
    if (!parsed) {
        unsigned char head[64] = {};
        std::fseek(f.get(), 0, SEEK_SET);
        const std::size_t got = std::fread(head, 1, sizeof head, f.get());
        const std::uint64_t eof = detail::hdf5_end_of_file(head, got);
        if (eof != 0 && eof > size)
            throw io_error(
                fmt::format("{} '{}' is truncated: it is {} bytes long, its HDF5 end of file is at {} (it is "
                            "left as it is)",
                            what, path, size, eof));
        if (eof != 0 && eof < size)
            throw io_error(
                fmt::format("{} '{}' is damaged: it is {} bytes long, its HDF5 end of file is at {}, and its "
                            "byte trailer cannot be read (a cut or changed file; it is left as it is)",
                            what, path, size, eof));
        return out;  // written before trailers existed, or not by tellin
    }
    unsigned long long stated_hash = 0, stated_size = 0;
    const std::string fields = trailer.substr(byte_trailer_magic.size());
    if (std::sscanf(fields.c_str(), "%16llx %20llu", &stated_hash, &stated_size) != 2 ||
        stated_size != size - byte_trailer_size)
        throw io_error(
            fmt::format("{} '{}' is damaged: its byte trailer states {} bytes, the file holds {} before it "
                        "(it is left as it is)",
                        what, path, stated_size, size - byte_trailer_size));
    const auto st = detail::new_xxh3();
    std::vector<unsigned char> buf(std::size_t(1) << 20);
    std::fseek(f.get(), 0, SEEK_SET);
    for (std::uint64_t left = stated_size; left > 0;) {
        const std::size_t want = std::size_t(std::min<std::uint64_t>(left, buf.size()));
        if (std::fread(buf.data(), 1, want, f.get()) != want)
            throw io_error(fmt::format("error reading {} '{}': {}", what, path, std::strerror(errno)));
        XXH3_64bits_update(st.get(), buf.data(), want);
        left -= want;
    }
    const std::uint64_t actual = XXH3_64bits_digest(st.get());
    if (actual != stated_hash)
        throw io_error(
            fmt::format("{} '{}' is corrupt: its bytes hash to xxh3-64:{:016x}, its trailer says "
                        "xxh3-64:{:016x} (a changed or damaged byte; the file is left as it is)",
                        what, path, actual, stated_hash));
    out.has_trailer = true;
    out.digest = fmt::format("xxh3-64:{:016x}", actual);
    out.size = stated_size;
    return out;
}

}  // namespace tellin::io
