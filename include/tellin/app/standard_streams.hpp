#pragma once
// Standard output and error that never stop a run. A long run writes its
// messages to stdout and its progress to stderr, and a user may close either
// (`2>&-`), pipe it into a reader that quits (`| head -1`, quitting `less`)
// or lose the terminal. None of these may cost the run: after
// guard_standard_streams() (guarded_main calls it), stdout and stderr are
// streams whose writes always succeed as far as the program sees; the first
// write that the descriptor refuses (EPIPE, EBADF, EIO) turns that stream off
// (what follows is dropped) and is remembered, so the run can say so in its
// record (lost_streams_text). SIGPIPE is ignored, so a broken pipe is such a
// refused write instead of a kill, and so is SIGXFSZ, so that a file over the
// size limit is a failed write its writer reports (an io_error, exit 3)
// instead of a kill without a message. A standard descriptor that is closed
// when the program starts is given /dev/null first, so that no file the
// program opens later becomes "stderr" and receives its messages.
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <unistd.h>

namespace tellin::app {

namespace detail {

struct guarded_stream {
    int fd;
    std::atomic<int> lost{0};  // errno of the first refused write, 0 while it works
};

inline guarded_stream& stream_state(int fd) {
    static guarded_stream streams[3] = {{0}, {1}, {2}};
    return streams[fd];
}

// fopencookie's write: every byte is accepted; those the descriptor refuses are dropped.
inline ssize_t guarded_write(void* cookie, const char* buf, std::size_t n) {
    auto* st = static_cast<guarded_stream*>(cookie);
    for (std::size_t done = 0; done < n && st->lost.load() == 0;) {
        const ssize_t w = ::write(st->fd, buf + done, n - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            st->lost = w < 0 ? errno : EIO;
            break;
        }
        done += std::size_t(w);
    }
    return ssize_t(n);
}

inline bool& streams_guarded() {
    static bool guarded = false;
    return guarded;
}

}  // namespace detail

/// Make stdout (line-buffered) and stderr (unbuffered) guarded streams over
/// descriptors 1 and 2, and ignore SIGPIPE and SIGXFSZ (idempotent).
inline void guard_standard_streams() {
    if (detail::streams_guarded()) return;
    detail::streams_guarded() = true;
    // A descriptor 0, 1 or 2 that is closed would be the next file opened (a
    // lock, a checkpoint), and its messages would be written into that file:
    // /dev/null takes its place, and the stream counts as lost.
    for (int fd = 0; fd <= 2; ++fd) {
        if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
        const int null = ::open("/dev/null", O_RDWR);
        if (null >= 0 && null != fd) {
            ::dup2(null, fd);
            ::close(null);
        }
        detail::stream_state(fd).lost = EBADF;
    }
    std::signal(SIGPIPE, SIG_IGN);
    std::signal(SIGXFSZ, SIG_IGN);
    auto open = [](int fd, int buffering) -> std::FILE* {
        const cookie_io_functions_t io{nullptr, detail::guarded_write, nullptr, nullptr};
        std::FILE* f = fopencookie(&detail::stream_state(fd), "w", io);
        if (f) std::setvbuf(f, nullptr, buffering, buffering == _IONBF ? 0 : BUFSIZ);
        return f;
    };
    std::fflush(stdout);
    std::fflush(stderr);
    if (std::FILE* f = open(1, _IOLBF)) stdout = f;
    if (std::FILE* f = open(2, _IONBF)) stderr = f;
}

/// The errno of the first write that descriptor 1 or 2 refused (0: none).
[[nodiscard]] inline int lost_stream(int fd) { return detail::stream_state(fd).lost.load(); }

/// Whether `f` is a guarded standard stream that has been turned off.
[[nodiscard]] inline bool stream_lost(std::FILE* f) {
    return detail::streams_guarded() && ((f == stdout && lost_stream(1)) || (f == stderr && lost_stream(2)));
}

/// "stderr: Broken pipe" (and stdout's), or "" while both work.
[[nodiscard]] inline std::string lost_streams_text() {
    std::string out;
    for (int fd : {1, 2})
        if (const int e = lost_stream(fd))
            out += (out.empty() ? "" : "; ") + std::string(fd == 1 ? "stdout" : "stderr") + ": " + std::strerror(e);
    return out;
}

}  // namespace tellin::app
