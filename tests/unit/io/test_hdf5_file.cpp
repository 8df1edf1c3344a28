// io/hdf5_file.hpp: round trips of every element type.
#include <doctest/doctest.h>
#include <tellin/io/hdf5_file.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include "io_support.hpp"

using namespace tellin;
using namespace tellin::test;
namespace fs = std::filesystem;

TEST_CASE("hdf5_file: round trip of every element type, strict types on read") {
    temp_dir dir("h5");
    const std::string p = dir.file("a.h5");
    const std::vector<double> d{1.5, -2.25, 1e-300};
    const std::vector<std::int32_t> i32{1, -2, 2147483647};
    const std::vector<std::int64_t> i64{-9000000000LL};
    const std::vector<std::uint64_t> u64{18446744073709551615ULL, 0};
    const std::vector<std::int8_t> i8{-1, 0, 127};
    const std::vector<vec3> v3{vec3(1, 2, 3), vec3(-4, 5.5, 1e-9)};
    {
        auto f = io::hdf5_file::create(p);
        f.write("a/b/c/d", d);
        f.write("i32", i32);
        f.write("i64", i64);
        f.write("u64", u64);
        f.write("i8", i8);
        f.write("v3", v3);
        f.write("empty", std::vector<vec3>{});
        f.write_scalar("flag", true);
        f.write_attribute("a/b", "label", std::string("hello"));
        f.write_attribute("/", "n", std::uint64_t(7));
    }
    auto f = io::hdf5_file::open(p);
    CHECK(f.read<double>("a/b/c/d") == d);
    CHECK(f.read<std::int32_t>("i32") == i32);
    CHECK(f.read<std::int64_t>("i64") == i64);
    CHECK(f.read<std::uint64_t>("u64") == u64);
    CHECK(f.read<std::int8_t>("i8") == i8);
    CHECK(f.read<vec3>("v3") == v3);
    CHECK(f.read<vec3>("empty").empty());
    CHECK(f.dims("v3") == std::vector<hsize_t>{2, 3});
    CHECK(f.read_scalar<bool>("flag"));
    CHECK(f.read_attribute<std::string>("a/b", "label") == "hello");
    CHECK(f.read_attribute<std::uint64_t>("/", "n") == 7);
    CHECK(f.exists("a/b/c"));
    CHECK_FALSE(f.exists("a/x/c"));
    // No silent conversions: int32 is not read as uint64, 1-D not as N x 3.
    CHECK_THROWS_AS(f.read<std::uint64_t>("i32"), io_error);
    CHECK_THROWS_AS(f.read<vec3>("a/b/c/d"), io_error);
    const std::string msg = io_error_message([&] { (void)f.read<double>("nothing/here"); });
    CHECK(msg.find(p) != std::string::npos);
    CHECK(msg.find("nothing/here") != std::string::npos);
}
