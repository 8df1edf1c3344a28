#pragma once
// Read back a time series written by tellin::io::time_series (the swimmer's
// series.h5: t, theta_deg, opening, y, ydot, Fy_total, Fy_<wing>_<face>...)
// read-only, as named columns, for the after-the-fact analyses.
#include <tellin/core/error.hpp>
#include <tellin/io/hdf5_file.hpp>

#include <map>
#include <string>
#include <vector>

namespace tellin::analysis {

struct series_columns {
    std::vector<std::string> names;  // in file order
    std::map<std::string, std::vector<double>> data;
    [[nodiscard]] const std::vector<double>& operator[](const std::string& name) const {
        const auto it = data.find(name);
        if (it == data.end()) fail("time series has no column '{}'", name);
        return it->second;
    }
    [[nodiscard]] bool has(const std::string& name) const { return data.count(name) != 0; }
};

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
