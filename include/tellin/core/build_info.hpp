#pragma once
// Which build produced a result: the tellin commit (when the build generated
// tellin/build_commit.h, as tellin's own executables do; "unknown" in a
// user's project), the instruction set it was compiled for and the compiler.
// Run directories record it, and a resume by another build says so.
#include <fmt/core.h>

#include <string>

#if __has_include(<tellin/build_commit.h>)
#include <tellin/build_commit.h>
#endif
#ifndef TELLIN_GIT_COMMIT
#define TELLIN_GIT_COMMIT "unknown"
#endif

namespace tellin {

/// The widest vector instruction set the code was compiled for.
[[nodiscard]] inline const char* build_target() {
#if defined(__AVX512F__)
    return "x86-64 avx512";
#elif defined(__AVX2__)
    return "x86-64 avx2";
#elif defined(__SSE4_2__)
    return "x86-64 sse4.2";
#elif defined(__x86_64__)
    return "x86-64 sse2";
#elif defined(__aarch64__)
    return "aarch64";
#else
    return "generic";
#endif
}

/// "commit <c>, <target>, <compiler>".
[[nodiscard]] inline std::string build_description() {
#if defined(__VERSION__)
    const char* compiler = __VERSION__;
#else
    const char* compiler = "unknown compiler";
#endif
    return fmt::format("commit {}, {}, {}", TELLIN_GIT_COMMIT, build_target(), compiler);
}

}  // namespace tellin
