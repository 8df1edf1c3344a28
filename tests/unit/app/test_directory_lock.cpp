// app/directory_lock.hpp: one holder per run directory; unwritable folders fail first.
#include <doctest/doctest.h>
#include <tellin/app/directory_lock.hpp>

#include <csignal>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "support.hpp"

using namespace tellin;
namespace fs = std::filesystem;

TEST_CASE("directory_lock: one holder at a time; the kernel frees it when the holder dies") {
    const fs::path dir = fs::temp_directory_path() / ("tellin_lock_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    {
        app::directory_lock a(dir.string(), ".lock", app::directory_lock::mode::fail_if_held);
        CHECK(a.held());
        // flock locks belong to open file descriptions: a second open in this
        // process conflicts just as another process would
        const std::string msg = test::message_of(
            [&] { app::directory_lock b(dir.string(), ".lock", app::directory_lock::mode::fail_if_held); });
        CHECK(msg.find("in use by another process") != std::string::npos);
        CHECK(msg.find(std::to_string(::getpid())) != std::string::npos);
    }
    // released by the destructor
    CHECK_NOTHROW(app::directory_lock(dir.string(), ".lock", app::directory_lock::mode::fail_if_held));
    // a child that takes the lock and is killed with SIGKILL leaves it free
    const pid_t child = ::fork();
    if (child == 0) {
        app::directory_lock c(dir.string(), ".lock", app::directory_lock::mode::fail_if_held);
        ::pause();
        ::_exit(0);
    }
    ::usleep(200000);
    CHECK_THROWS_AS(app::directory_lock(dir.string(), ".lock", app::directory_lock::mode::fail_if_held), io_error);
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    CHECK_NOTHROW(app::directory_lock(dir.string(), ".lock", app::directory_lock::mode::fail_if_held));
    fs::remove_all(dir);
}

TEST_CASE("require_writable_directory: a read-only or missing folder fails before any work") {
    const fs::path dir = fs::temp_directory_path() / ("tellin_ro_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    CHECK_NOTHROW(app::require_writable_directory(dir.string(), "beds"));
    CHECK(fs::is_empty(dir));  // the probe file is gone
    CHECK(test::message_of([&] { app::require_writable_directory((dir / "nope").string(), "beds"); }).find("not a directory") !=
          std::string::npos);
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() != 0) {  // root writes anywhere; the scenario test covers it with a read-only mount
        CHECK(test::message_of([&] { app::require_writable_directory(dir.string(), "beds"); }).find("not writable") !=
              std::string::npos);
    }
    fs::permissions(dir, fs::perms::owner_all);
    fs::remove_all(dir);
}
