// io/text_file.hpp: atomic text writes.
#include <doctest/doctest.h>
#include <tellin/io/text_file.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include "io_support.hpp"

using namespace tellin;
using namespace tellin::test;
namespace fs = std::filesystem;

TEST_CASE("write_text_atomic: whole file or the old one") {
    temp_dir dir("text");
    const std::string p = dir.file("summary.toml");
    io::write_text_atomic(p, "a = 1\n");
    CHECK(io::read_text_file(p) == "a = 1\n");
    io::write_text_atomic(p, "a = 2\ncomplete = true\n");
    CHECK(io::read_text_file(p) == "a = 2\ncomplete = true\n");
    CHECK_FALSE(fs::exists(p + ".tmp"));
    const std::string msg = io_error_message([&] { io::write_text_atomic(dir.file("missing/x.toml"), "x"); });
    CHECK(msg.find("missing/x.toml") != std::string::npos);
    CHECK(io::read_text_file(p) == "a = 2\ncomplete = true\n");
}
