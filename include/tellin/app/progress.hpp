#pragma once
// A progress line for long runs: steps done, simulated time, rate and ETA,
// printed at most every `interval` seconds of wall time. A run that goes on
// from a checkpoint says so (resumed_from): its rate and ETA count only the
// steps this process ran, not those before the checkpoint. A progress line
// whose stream has been lost (a closed terminal, a reader that quit:
// app/standard_streams.hpp) is no longer written.
#include <tellin/app/standard_streams.hpp>

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace tellin::app {

class progress {
public:
    progress(std::string label, std::uint64_t total_steps, double interval_s = 5.0, std::FILE* out = stderr)
        : label_(std::move(label)),
          total_(total_steps),
          interval_(interval_s),
          out_(out),
          start_(clock::now()),
          last_(start_) {}

    /// The run goes on from step `first` (a checkpoint's): the rate is that of
    /// the steps after it.
    progress& resumed_from(std::uint64_t first) {
        first_ = first;
        return *this;
    }

    void update(std::uint64_t done, double sim_time, std::size_t particles = 0, bool force = false) {
        const auto now = clock::now();
        if (stream_lost(out_) || (!force && seconds(now - last_) < interval_)) return;
        last_ = now;
        const double el = seconds(now - start_);
        const double rate = el > 0 && done > first_ ? (done - first_) / el : 0;
        const std::string eta = done >= total_ ? hms(0) : rate > 0 ? hms((total_ - done) / rate) : "unknown";
        fmt::print(
            out_,
            "[{}] step {}/{} ({:.1f}%)  t = {:.4f} s  {:.0f} steps/s  {:.3g} particle-steps/s  elapsed {}  ETA {}\n",
            label_, done, total_, total_ ? 100.0 * done / total_ : 100.0, sim_time, rate, rate * particles, hms(el),
            eta);
        std::fflush(out_);
    }
    [[nodiscard]] double elapsed() const { return seconds(clock::now() - start_); }

    static std::string hms(double s) {
        const long t = std::lround(s);  // s >= 0
        return fmt::format("{:02}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
    }

private:
    using clock = std::chrono::steady_clock;
    static double seconds(clock::duration d) { return std::chrono::duration<double>(d).count(); }
    std::string label_;
    std::uint64_t total_, first_ = 0;
    double interval_;
    std::FILE* out_;
    clock::time_point start_, last_;
};

}  // namespace tellin::app
