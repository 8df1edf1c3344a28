// io/time_series.hpp: append, reopen, truncate on resume.
#include <doctest/doctest.h>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/time_series.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "io_support.hpp"

using namespace tellin;
using namespace tellin::test;
namespace fs = std::filesystem;

TEST_CASE("time_series: append, reopen to append, refuse other columns, truncate on resume") {
    temp_dir dir("series");
    const std::string p = dir.file("energy.h5");
    const std::vector<std::string> cols{"t", "E_kin", "E_el"};
    {
        io::time_series ts(p, cols, std::nullopt, /*buffer_rows=*/2);  // small buffer: exercise auto flush
        for (int k = 1; k <= 5; ++k) ts.append({0.1 * k, 10.0 * k, -1.0 * k});
        CHECK(ts.rows() == 5);
        CHECK_THROWS_AS(ts.append({1.0, 2.0}), input_error);
        CHECK(ts.column("E_kin") == std::vector<double>{10, 20, 30, 40, 50});
    }
    {
        io::time_series ts(p, cols);
        CHECK(ts.rows() == 5);
        for (int k = 6; k <= 8; ++k) ts.append({0.1 * k, 10.0 * k, -1.0 * k});
        ts.close();
    }
    {
        auto f = io::hdf5_file::open(p);
        CHECK(f.read<double>("E_el") == std::vector<double>{-1, -2, -3, -4, -5, -6, -7, -8});
        CHECK(f.read_string_list_attribute("/", "columns") == cols);
    }
    SUBCASE("other columns are refused and the file kept") {
        const std::string msg = io_error_message([&] { io::time_series ts(p, {"t", "E_kin"}); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("E_el") != std::string::npos);
        io::time_series ts(p, cols);
        CHECK(ts.rows() == 8);
    }
    SUBCASE("resume from a checkpoint at t = 0.3 drops the later rows") {
        {
            io::time_series ts(p, cols, 0.3 + 1e-12);
            CHECK(ts.rows() == 3);
            ts.append({0.4, 40.5, -4.5});
        }
        io::time_series ts(p, cols);
        CHECK(ts.column("t").size() == 4);
        CHECK(ts.column("E_kin") == std::vector<double>{10, 20, 30, 40.5});
        ts.truncate_after(0.0);
        CHECK(ts.rows() == 0);
    }
    SUBCASE("a flush cut short by a crash: columns are cut to whole rows") {
        {
            auto f = io::hdf5_file::open(p, io::open_mode::read_write);
            auto d = f.open_dataset("E_el");
            const hsize_t shorter = 6;
            REQUIRE(H5Dset_extent(d.get(), &shorter) >= 0);
        }
        io::time_series ts(p, cols);
        CHECK(ts.rows() == 6);
        CHECK(ts.column("t").size() == 6);
        CHECK(ts.column("E_kin").size() == 6);
    }
    SUBCASE("a file that is not a time series is not touched") {
        const std::string other = dir.file("other.h5");
        std::ofstream(other) << "notes";
        CHECK_THROWS_AS(io::time_series(other, cols), io_error);
        std::stringstream t;
        t << std::ifstream(other).rdbuf();
        CHECK(t.str() == "notes");
    }
}
