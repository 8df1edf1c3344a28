#pragma once
// tellin reports bad input with exceptions whose message names the offending
// value and the limit it broke ("time step 5.0e-6 s exceeds ...").
#include <fmt/core.h>
#include <stdexcept>
#include <string>

namespace tellin {

struct error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Thrown by input validation (config values, time-step check, geometry).
struct input_error : error {
    using error::error;
};

/// Thrown when a file (checkpoint, particle file) cannot be read or written.
struct io_error : error {
    using error::error;
};

/// Thrown when a run's state leaves its physical bounds (particles lost
/// through a wall, overlaps past any contact law's validity): the run stops
/// with its own exit code (4) instead of reporting a broken state as a result.
struct state_error : error {
    using error::error;
};

template <class... Args>
[[noreturn]] void fail(fmt::format_string<Args...> f, Args&&... args) {
    throw input_error(fmt::format(f, std::forward<Args>(args)...));
}

/// Require lo <= value <= hi, naming the quantity in the error.
inline void require_range(const char* name, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi)) fail("{} = {} is out of range [{}, {}]", name, value, lo, hi);
}
inline void require_positive(const char* name, double value) {
    if (!(value > 0.0)) fail("{} = {} must be > 0", name, value);
}
inline void require_non_negative(const char* name, double value) {
    if (!(value >= 0.0)) fail("{} = {} must be >= 0", name, value);
}

}  // namespace tellin
