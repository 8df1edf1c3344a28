#pragma once
// Wing-angle bookkeeping shared by the in-situ analyses: when a requested
// angle is reached in each stroke, and averages binned in theta per stroke
// over cycles (phase averaging, paper figures 3, 4c-e, 5 inset).
//
// Stroke convention (docs/scallop.md): theta goes from theta_c to theta_o in
// T/2 (opening, t/T in [k, k + 1/2)) and back in T/2 (closing) at constant
// omega = 2 (theta_o - theta_c) / T, t counted from the start of the stroke.
#include <tellin/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace tellin::analysis {

struct stroke_event {
    double time = 0;   // from the stroke start (s)
    double theta = 0;  // rad
    bool opening = true;
    int cycle = 0;
};

/// The instants at which theta equals each of `angles` (rad), in both
/// strokes of cycles [first_cycle, first_cycle + cycles), sorted by time.
/// theta_o is reached at the end of the opening stroke (listed as opening),
/// theta_c at the start of the opening stroke (t = k T).
inline std::vector<stroke_event> angle_schedule(double theta_c, double theta_o, double period, int first_cycle,
                                                int cycles, const std::vector<double>& angles) {
    if (!(theta_o > theta_c && period > 0)) fail("angle_schedule: need theta_o > theta_c and T > 0");
    const double omega = 2 * (theta_o - theta_c) / period;
    std::vector<stroke_event> ev;
    for (int k = first_cycle; k < first_cycle + cycles; ++k)
        for (double a : angles) {
            if (a < theta_c - 1e-12 || a > theta_o + 1e-12)
                fail("angle_schedule: {} rad outside [theta_c, theta_o]", a);
            const double t0 = k * period;
            ev.push_back({t0 + (a - theta_c) / omega, a, true, k});
            // closing passes a on the way back; theta_o itself only once, theta_c at the cycle's end
            if (a < theta_o - 1e-12) ev.push_back({t0 + period / 2 + (theta_o - a) / omega, a, false, k});
        }
    // stable: at t = (k + 1) T the end of closing of cycle k comes before the start of cycle k + 1
    std::stable_sort(ev.begin(), ev.end(),
                     [](const stroke_event& a, const stroke_event& b) { return a.time < b.time; });
    return ev;
}

/// Averages binned in theta, one set of bins per stroke: bin b of a stroke
/// covers [theta_c + b w, theta_c + (b + 1) w), w = (theta_o - theta_c)/bins.
class theta_bins {
public:
    theta_bins(double theta_c, double theta_o, std::size_t bins)
        : lo_(theta_c), hi_(theta_o), bins_(bins), sum_(2 * bins, 0.0), sq_(2 * bins, 0.0), n_(2 * bins, 0) {
        if (!(theta_o > theta_c && bins > 0)) fail("theta_bins: need theta_o > theta_c and bins > 0");
    }
    void add(double theta, bool opening, double value) {
        const std::size_t k = slot(theta, opening);
        sum_[k] += value;
        sq_[k] += value * value;
        ++n_[k];
    }
    [[nodiscard]] std::size_t bins() const { return bins_; }
    [[nodiscard]] double centre(std::size_t b) const { return lo_ + (double(b) + 0.5) * (hi_ - lo_) / double(bins_); }
    [[nodiscard]] std::size_t count(std::size_t b, bool opening) const { return n_[index(b, opening)]; }
    [[nodiscard]] double mean(std::size_t b, bool opening) const {
        const std::size_t k = index(b, opening);
        return n_[k] ? sum_[k] / double(n_[k]) : std::nan("");
    }
    /// Sample standard deviation of the values in the bin (NaN below 2).
    [[nodiscard]] double spread(std::size_t b, bool opening) const {
        const std::size_t k = index(b, opening);
        if (n_[k] < 2) return std::nan("");
        const double m = sum_[k] / double(n_[k]);
        return std::sqrt(std::max(0.0, (sq_[k] - double(n_[k]) * m * m) / double(n_[k] - 1)));
    }

private:
    [[nodiscard]] std::size_t index(std::size_t b, bool opening) const {
        return (opening ? 0 : bins_) + std::min(b, bins_ - 1);
    }
    [[nodiscard]] std::size_t slot(double theta, bool opening) const {
        const double u = (theta - lo_) / (hi_ - lo_) * double(bins_);
        const auto b = std::size_t(std::clamp(std::floor(u), 0.0, double(bins_ - 1)));  // theta_o falls in the last bin
        return index(b, opening);
    }
    double lo_, hi_;
    std::size_t bins_;
    std::vector<double> sum_, sq_;
    std::vector<std::size_t> n_;
};

}  // namespace tellin::analysis
