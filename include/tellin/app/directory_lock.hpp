#pragma once
// Folders that a run writes into: checked writable before any work, and held
// by one process at a time.
//
// directory_lock takes flock(2) on `<dir>/<name>`: the kernel releases it
// when the process ends, however it ends, so a SIGKILL leaves nothing to
// clean up. The lock file holds the holder's pid, for the error message only.
#include <tellin/app/interrupt.hpp>
#include <tellin/core/error.hpp>

#include <fmt/core.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace tellin::app {

/// Throw io_error unless a file can be created in `dir` (probed by creating
/// and removing one, which is what the run will do).
inline void require_writable_directory(const std::string& dir, const std::string& role) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw io_error(fmt::format("{} '{}' is not a directory", role, dir));
    std::string probe = dir + "/.tellin_write_test.XXXXXX";
    const int fd = ::mkstemp(probe.data());
    if (fd < 0)
        throw io_error(
            fmt::format("{} '{}' is not writable ({}); nothing was computed", role, dir, std::strerror(errno)));
    ::close(fd);
    ::unlink(probe.c_str());
}

class directory_lock {
public:
    enum class mode { fail_if_held, wait };

    directory_lock() = default;
    /// Lock `<dir>/<name>`. With mode::fail_if_held a lock held by another
    /// process is an io_error; with mode::wait this blocks until it is free
    /// (`on_wait` is called once before waiting) or SIGTERM/SIGINT interrupts it
    /// (app::interrupted).
    template <class OnWait = void (*)()>
    directory_lock(
        const std::string& dir, const std::string& name, mode m, OnWait on_wait = [] {})
        : path_(dir + "/" + name) {
        fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd_ < 0) throw io_error(fmt::format("cannot create lock file '{}': {}", path_, std::strerror(errno)));
        if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
            if (errno != EWOULDBLOCK) fail_errno("cannot lock");
            if (m == mode::fail_if_held) {
                const std::string who = holder();
                ::close(std::exchange(fd_, -1));
                throw io_error(
                    fmt::format("'{}' is in use by another process{} (lock '{}'); wait for it to finish or "
                                "use another directory",
                                dir, who.empty() ? "" : " (pid " + who + ")", path_));
            }
            on_wait();
            while (::flock(fd_, LOCK_EX) != 0) {
                if (errno != EINTR) fail_errno("cannot lock");
                if (interrupt_requested()) {
                    ::close(std::exchange(fd_, -1));
                    throw_if_interrupted("the wait for a lock");
                }
            }
        }
        // Record our pid (best effort: the lock itself is what counts).
        if (::ftruncate(fd_, 0) == 0) {
            const std::string pid = std::to_string(::getpid()) + "\n";
            [[maybe_unused]] const auto n = ::pwrite(fd_, pid.data(), pid.size(), 0);
        }
    }
    directory_lock(directory_lock&& o) noexcept : path_(std::move(o.path_)), fd_(std::exchange(o.fd_, -1)) {}
    directory_lock& operator=(directory_lock&& o) noexcept {
        if (this != &o) {
            release();
            path_ = std::move(o.path_);
            fd_ = std::exchange(o.fd_, -1);
        }
        return *this;
    }
    directory_lock(const directory_lock&) = delete;
    directory_lock& operator=(const directory_lock&) = delete;
    ~directory_lock() { release(); }

    [[nodiscard]] bool held() const { return fd_ >= 0; }
    [[nodiscard]] const std::string& path() const { return path_; }

    void release() {
        if (fd_ >= 0) ::close(std::exchange(fd_, -1));  // closing drops the flock
    }

private:
    [[noreturn]] void fail_errno(const char* what) {
        const int e = errno;
        ::close(std::exchange(fd_, -1));
        throw io_error(fmt::format("{} '{}': {}", what, path_, std::strerror(e)));
    }
    [[nodiscard]] std::string holder() const {
        char buf[32] = {};
        const auto n = ::pread(fd_, buf, sizeof buf - 1, 0);
        std::string s(buf, n > 0 ? std::size_t(n) : 0);
        while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
        return s;
    }

    std::string path_;
    int fd_ = -1;
};

}  // namespace tellin::app
