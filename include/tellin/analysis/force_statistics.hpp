#pragma once
// Contact-force statistics (paper appendix B, figure 11): the probability
// density P(F) on logarithmic bins, the complementary cumulative distribution
// S(F) = P(X >= F), the same for F/<F>, and the two families of strong-force
// thresholds of figure 12:
//   quantile:  F_c = S^-1(q), the top fraction q of the forces (q = 0.001 is
//              the paper's "top 0.1 %", F_c ~ 1.0 mN frictional, 0.8 mN mu = 0);
//   mean:      F_c = k <F>, k = 1, 2, 5 (the instantaneous mean force).
// Inputs are plain arrays of force magnitudes, so the same code serves a
// live scene (contact_snapshot::force) and a snapshot file.
#include <tellin/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

namespace tellin::analysis {

inline double mean_force(const std::vector<double>& f) {
    if (f.empty()) return 0;
    double s = 0;
    for (double v : f) s += v;  // fixed order: reproducible
    return s / double(f.size());
}

/// S(F) = fraction of the forces >= F.
inline double survival(const std::vector<double>& f, double F) {
    if (f.empty()) return 0;
    std::size_t n = 0;
    for (double v : f) n += v >= F;
    return double(n) / double(f.size());
}

/// F_c = S^-1(q): the largest force outside the top fraction q, so that
/// exactly floor(q N) forces (barring ties) are strictly above it, as the
/// strong-contact count N_c (|F| > F_c) needs. q >= 1 gives 0.
inline double quantile_threshold(std::vector<double> f, double q) {
    if (!(q > 0)) fail("quantile_threshold: q = {} must be > 0", q);
    if (f.empty() || q >= 1) return 0;
    const auto top = std::size_t(std::floor(q * double(f.size())));
    if (top >= f.size()) return 0;
    // the (top + 1)-th largest value
    auto nth = f.begin() + std::ptrdiff_t(top);
    std::nth_element(f.begin(), nth, f.end(), std::greater<>());
    return *nth;
}

/// F_c = k <F>.
inline double mean_threshold(const std::vector<double>& f, double k) { return k * mean_force(f); }

/// A distribution on logarithmic bins: edges[b] .. edges[b+1] (geometric),
/// centre = geometric mean of the edges.
struct log_histogram {
    std::vector<double> edges;     // bins + 1 values
    std::vector<double> centre;    // bins
    std::vector<double> density;   // P(F): count / (N width), integrates to the fraction inside the range
    std::vector<double> survival;  // S(edges[b]) = P(X >= edges[b]), at every edge
    std::size_t samples = 0, below = 0, above = 0;  // outside [edges.front(), edges.back())
};

/// P(F) and S(F) of the values f on `bins` geometric bins over [lo, hi).
/// Values outside the range are counted in below/above and still enter S.
inline log_histogram log_distribution(const std::vector<double>& f, double lo, double hi, std::size_t bins) {
    if (!(lo > 0 && hi > lo && bins > 0))
        fail("log_distribution: need 0 < lo < hi and bins > 0 (got {}, {}, {})", lo, hi, bins);
    log_histogram h;
    h.samples = f.size();
    const double r = std::log(hi / lo);
    for (std::size_t b = 0; b <= bins; ++b) h.edges.push_back(lo * std::exp(r * double(b) / double(bins)));
    h.edges.back() = hi;
    std::vector<std::size_t> count(bins, 0);
    for (double v : f) {
        if (!(v >= lo)) {
            ++h.below;
            continue;
        }
        if (v >= hi) {
            ++h.above;
            continue;
        }
        auto b = std::size_t(std::floor(std::log(v / lo) / r * double(bins)));
        b = std::min(b, bins - 1);
        // round-off at an edge: keep the bin consistent with the stored edges
        if (v < h.edges[b])
            --b;
        else if (b + 1 < bins && v >= h.edges[b + 1])
            ++b;
        ++count[b];
    }
    const double n = std::max<double>(1, double(f.size()));
    h.survival.assign(bins + 1, 0);
    std::size_t tail = h.above;
    h.survival[bins] = double(tail) / n;
    for (std::size_t b = bins; b-- > 0;) {
        tail += count[b];
        h.survival[b] = double(tail) / n;
    }
    for (std::size_t b = 0; b < bins; ++b) {
        h.centre.push_back(std::sqrt(h.edges[b] * h.edges[b + 1]));
        h.density.push_back(double(count[b]) / (n * (h.edges[b + 1] - h.edges[b])));
    }
    return h;
}

/// The same for F/<F> (figure 11b, d): the forces divided by their mean.
inline log_histogram normalised_log_distribution(const std::vector<double>& f, double lo, double hi, std::size_t bins) {
    const double m = mean_force(f);
    std::vector<double> g(f);
    if (m > 0)
        for (double& v : g) v /= m;
    return log_distribution(g, lo, hi, bins);
}

}  // namespace tellin::analysis
