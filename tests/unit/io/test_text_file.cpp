// io/text_file.hpp: atomic text writes.
#include <doctest/doctest.h>
#include <tellin/io/text_file.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

using namespace tellin;
namespace fs = std::filesystem;

namespace {
/// A fresh folder per test case, removed at the end.
struct temp_dir {
    fs::path path;
    explicit temp_dir(const std::string& name)
        : path(fs::temp_directory_path() / ("tellin_io_" + name + "_" + std::to_string(::getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~temp_dir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    [[nodiscard]] std::string file(const std::string& name) const { return (path / name).string(); }
};

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const io_error& e) {
        return e.what();
    }
    return "(no io_error)";
}
}  // namespace

TEST_CASE("write_text_atomic: whole file or the old one") {
    temp_dir dir("text");
    const std::string p = dir.file("summary.toml");
    io::write_text_atomic(p, "a = 1\n");
    CHECK(io::read_text_file(p) == "a = 1\n");
    io::write_text_atomic(p, "a = 2\ncomplete = true\n");
    CHECK(io::read_text_file(p) == "a = 2\ncomplete = true\n");
    CHECK_FALSE(fs::exists(p + ".tmp"));
    const std::string msg = message_of([&] { io::write_text_atomic(dir.file("missing/x.toml"), "x"); });
    CHECK(msg.find("missing/x.toml") != std::string::npos);
    CHECK(io::read_text_file(p) == "a = 2\ncomplete = true\n");
}
