#pragma once
// Exact volume of the intersection of a sphere with an axis-aligned box, in
// closed form (the quantity of Strobl, Formella & Poeschel 2016, J. Comput.
// Phys. 311, 158-172; derived independently here, no sampling).
//
// Everything reduces to one primitive on the unit ball B:
//
//   corner(a, b, c) = vol(B  and  x > a, y > b, z > c),   a, b, c >= 0.
//
// Slicing at height z, the cut is a disk of radius rho = sqrt(1 - z^2)
// restricted to the quadrant x > a, y > b, whose area is
//
//   A(z) = rho^2/2 (pi/2 - asin(a/rho) - asin(b/rho))
//          - (a sqrt(rho^2 - a^2) + b sqrt(rho^2 - b^2))/2 + a b,
//
// nonzero for z < z_m = sqrt(1 - a^2 - b^2). Integrating A over [c, z_m] in
// closed form (by parts for the asin terms; the remaining integrand is a
// rational function over sqrt(1 - a^2 - z^2)) gives corner = P(z_m) - P(c),
// with P below.
//
// A box is mapped into the unit ball's frame (centre at 0, lengths / r) and
// clipped to [-1, 1]^3. Each axis interval is then folded onto [0, 1] by the
// mirror symmetry of the ball: an interval that straddles 0 becomes two
// intervals [0, -lo] and [0, hi]. The box is the union of at most 8 folded
// boxes inside the positive octant, each the inclusion-exclusion of 8
// corner() terms. Folding (instead of reflecting corner() to negative
// arguments) keeps every term positive and no larger than an octant, so the
// cancellation stays small: the absolute error is a few 1e-16 r^3.
#include <tellin/core/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace tellin::analysis {

namespace detail {

inline constexpr double sb_pi = std::numbers::pi;

// The antiderivatives below take w = sqrt(1 - a^2 - z^2) as an argument
// instead of computing it: at the upper limit z_m it is exactly b (or a),
// while sqrt(s^2 - z_m^2) computed from z_m would cancel to sqrt(1e-16) =
// 1e-8, the error asin/sqrt then amplify. Angles are atan2 forms for the
// same reason: asin(z/s) = atan2(z, w), asin(a/sqrt(1 - z^2)) = atan2(a, w).

/// Antiderivative in z of sqrt(s2 - z^2), w = sqrt(s2 - z^2).
inline double sb_root_area(double z, double s2, double w) { return 0.5 * (z * w + s2 * std::atan2(z, w)); }

/// Antiderivative in z of (1 - z^2) asin(a / sqrt(1 - z^2)), for
/// 0 <= z <= sqrt(1 - a^2), w = sqrt(1 - a^2 - z^2). Integration by parts
/// with v = z - z^3/3 leaves (a/3) (z^2 - 2 + 2/(1 - z^2)) / w, whose last
/// term integrates to (2/3) atan(a z / w).
inline double sb_asin_term(double z, double a, double w) {
    if (a == 0) return 0;
    const double s2 = 1 - a * a;
    return (z - z * z * z / 3) * std::atan2(a, w) - (a / 3) * ((s2 / 2 - 2) * std::atan2(z, w) - 0.5 * z * w) -
           (2.0 / 3.0) * std::atan2(a * z, w);
}

/// Antiderivative in z of the quadrant area A(z) (see the file comment);
/// wa = sqrt(1 - a^2 - z^2), wb = sqrt(1 - b^2 - z^2).
inline double sb_primitive(double z, double a, double b, double wa, double wb) {
    return sb_pi / 4 * (z - z * z * z / 3) + a * b * z - 0.5 * (sb_asin_term(z, a, wa) + sb_asin_term(z, b, wb)) -
           0.5 * (a * sb_root_area(z, 1 - a * a, wa) + b * sb_root_area(z, 1 - b * b, wb));
}

}  // namespace detail

/// vol(unit ball and X > x, Y > y, Z > z) for x, y, z >= 0 (symmetric in
/// its arguments).
inline double unit_ball_corner(double x, double y, double z) {
    if (x * x + y * y + z * z >= 1) return 0;
    // Sorted so that zeros come first: two zeros make a quarter cap, whose
    // closed form is cheaper and exact; one zero drops an asin term.
    std::array<double, 3> s{x, y, z};
    std::sort(s.begin(), s.end());
    if (s[1] == 0) return detail::sb_pi / 12 * (1 - s[2]) * (1 - s[2]) * (2 + s[2]);
    // Integrate along the axis of the largest argument (z from s[2]), so a
    // zero, if any, is `a` and its asin term vanishes.
    const double zm = std::sqrt(std::max(1 - s[0] * s[0] - s[1] * s[1], 0.0));
    if (s[2] >= zm) return 0;
    const double a = s[0], b = s[1], c = s[2];
    const double wa = std::sqrt(std::max(1 - a * a - c * c, 0.0)), wb = std::sqrt(std::max(1 - b * b - c * c, 0.0));
    return std::max(detail::sb_primitive(zm, a, b, b, a) - detail::sb_primitive(c, a, b, wa, wb), 0.0);
}

/// One axis of a box in the unit ball's frame, folded onto [0, 1]: the union
/// of at most two intervals [lo_k, hi_k] with 0 <= lo_k < hi_k <= 1.
struct folded_axis {
    int pieces = 0;
    std::array<double, 2> lo{}, hi{};

    /// Fold [lo, hi] (already divided by the radius, centre at 0).
    static folded_axis of(double lo, double hi) {
        folded_axis f;
        lo = std::max(lo, -1.0);
        hi = std::min(hi, 1.0);
        if (!(lo < hi)) return f;
        auto add = [&f](double l, double h) {
            if (l < h) {
                f.lo[f.pieces] = l;
                f.hi[f.pieces] = h;
                ++f.pieces;
            }
        };
        if (lo >= 0)
            add(lo, hi);
        else if (hi <= 0)
            add(-hi, -lo);
        else {
            add(0, -lo);
            add(0, hi);
        }
        return f;
    }
    /// True if the interval covers the whole ball along this axis.
    [[nodiscard]] bool full() const { return pieces == 2 && lo[0] == 0 && lo[1] == 0 && hi[0] == 1 && hi[1] == 1; }
};

/// Volume of the unit ball inside the box given by three folded axes.
inline double unit_ball_box_volume(const folded_axis& X, const folded_axis& Y, const folded_axis& Z) {
    if (X.pieces == 0 || Y.pieces == 0 || Z.pieces == 0) return 0;
    if (X.full() && Y.full() && Z.full()) return 4.0 / 3.0 * detail::sb_pi;
    double v = 0;
    for (int i = 0; i < X.pieces; ++i)
        for (int j = 0; j < Y.pieces; ++j)
            for (int k = 0; k < Z.pieces; ++k) {
                // Inclusion-exclusion over the 8 corners of the folded box;
                // a corner at 1 contributes nothing and is skipped.
                const double xs[2] = {X.lo[i], X.hi[i]}, ys[2] = {Y.lo[j], Y.hi[j]}, zs[2] = {Z.lo[k], Z.hi[k]};
                for (int ex = 0; ex < 2; ++ex) {
                    if (xs[ex] >= 1) continue;
                    for (int ey = 0; ey < 2; ++ey) {
                        if (ys[ey] >= 1) continue;
                        for (int ez = 0; ez < 2; ++ez) {
                            if (zs[ez] >= 1) continue;
                            const double c = unit_ball_corner(xs[ex], ys[ey], zs[ez]);
                            v += ((ex + ey + ez) % 2 ? -c : c);
                        }
                    }
                }
            }
    return std::max(v, 0.0);
}

/// Exact volume of the sphere (centre, radius r) inside the box [lo, hi].
inline double sphere_box_volume(const vec3& centre, real r, const vec3& lo, const vec3& hi) {
    if (!(r > 0)) return 0;
    const folded_axis X = folded_axis::of((lo.x() - centre.x()) / r, (hi.x() - centre.x()) / r);
    const folded_axis Y = folded_axis::of((lo.y() - centre.y()) / r, (hi.y() - centre.y()) / r);
    const folded_axis Z = folded_axis::of((lo.z() - centre.z()) / r, (hi.z() - centre.z()) / r);
    return r * r * r * unit_ball_box_volume(X, Y, Z);
}

inline double sphere_box_volume(const vec3& centre, real r, const aabb& box) {
    return sphere_box_volume(centre, r, box.lo, box.hi);
}

}  // namespace tellin::analysis
