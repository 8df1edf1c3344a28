#pragma once
// A time series as named columns (what read_series in series.hpp returns):
// the analyses of series work on this and need no HDF5.
#include <tellin/core/error.hpp>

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

}  // namespace tellin::analysis
