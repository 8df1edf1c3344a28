#pragma once
// What the io tests share: a scratch folder per test case and the message of
// the io_error an action throws (the drop scene is in drop_scene.hpp).
#include <tellin/core/error.hpp>

#include <filesystem>
#include <functional>
#include <string>

#include <unistd.h>

namespace tellin::test {

namespace fs = std::filesystem;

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

/// The message of the io_error that f throws ("(no io_error)" if none).
inline std::string io_error_message(const std::function<void()>& f) {
    try {
        f();
    } catch (const io_error& e) {
        return e.what();
    }
    return "(no io_error)";
}

}  // namespace tellin::test
