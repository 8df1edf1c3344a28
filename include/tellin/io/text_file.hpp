#pragma once
// Small text outputs (summaries, tables, run records) written whole or not at
// all: the text goes to `path.tmp`, every write and the close are checked,
// the file is synced and renamed over `path`. A full disk or an unwritable
// folder is an io_error naming the file and the reason; `path` then still
// holds its previous contents (or does not exist).
#include <tellin/core/error.hpp>
#include <tellin/io/hdf5_file.hpp>  // detail::atomic_output

#include <fmt/core.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace tellin::io {

/// With `durable`, the data and the folder are synced (survives power loss).
inline void write_text_atomic(const std::string& path, std::string_view text, bool durable = true) {
    detail::atomic_output out(path);
    detail::write_file(out.temp_path(), text.data(), text.size());
    out.commit(durable);
}

/// The whole file, or an io_error naming it.
inline std::string read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw io_error(fmt::format("cannot read '{}': {}", path, std::strerror(errno)));
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) throw io_error(fmt::format("error reading '{}'", path));
    return s.str();
}

}  // namespace tellin::io
