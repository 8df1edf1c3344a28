#pragma once
// Read back a time series written by tellin::io::time_series (the swimmer's
// series.h5: t, theta_deg, opening, y, ydot, Fy_total, Fy_<wing>_<face>...)
// read-only, as named columns, for the after-the-fact analyses.
#include <tellin/analysis/series_columns.hpp>
#include <tellin/io/hdf5_file.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace tellin::analysis {

inline series_columns read_series(const std::string& path) {
    const io::hdf5_file f = io::hdf5_file::open(path);
    series_columns s;
    s.names = f.read_string_list_attribute("/", "columns");
    std::size_t n = std::size_t(-1);
    for (const auto& c : s.names) {
        auto v = f.read<double>(c);
        n = std::min(n, v.size());
        s.data.emplace(c, std::move(v));
    }
    for (auto& [name, v] : s.data) v.resize(n);  // a run cut during a flush: keep whole rows
    return s;
}

}  // namespace tellin::analysis
