#pragma once
// Whether a rotated box (a wing plate) and an axis-aligned box (a bin of a
// coarse-graining grid) intersect: the separating-axis test, exact for two
// boxes (Gottschalk, Lin & Manocha 1996): they are disjoint if and only if
// their projections are disjoint on one of 15 axes (the 3 + 3 face normals
// and the 9 cross products of their edges). Figure 3 masks exactly the bins
// a wing touches.
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

namespace tellin::analysis {

struct oriented_box {
    vec3 centre = vec3::Zero();
    mat3 axes = mat3::Identity();  // columns: unit edge directions
    vec3 half = vec3::Zero();      // half extents along them

    [[nodiscard]] std::array<vec3, 8> corners() const {
        std::array<vec3, 8> c;
        for (int k = 0; k < 8; ++k)
            c[k] = centre +
                   axes * vec3((k & 1 ? 1 : -1) * half.x(), (k & 2 ? 1 : -1) * half.y(), (k & 4 ? 1 : -1) * half.z());
        return c;
    }
};

/// The box whose corners are `points` (any order, duplicates allowed, as the
/// vertices of a snapshot's triangle mesh of a plate part).
inline oriented_box box_from_corners(std::span<const vec3> points) {
    std::vector<vec3> c;
    for (const auto& p : points)
        if (std::none_of(c.begin(), c.end(), [&](const vec3& q) { return (q - p).norm() <= 1e-12; })) c.push_back(p);
    if (c.size() != 8) fail("box_from_corners: {} distinct points, a box has 8", c.size());
    oriented_box b;
    for (const auto& p : c) b.centre += p / 8.0;
    // the three edges at corner 0 go to its three nearest corners
    std::vector<vec3> d;
    for (std::size_t k = 1; k < 8; ++k) d.push_back(c[k] - c[0]);
    std::sort(d.begin(), d.end(), [](const vec3& a, const vec3& e) { return a.norm() < e.norm(); });
    for (int a = 0; a < 3; ++a) {
        b.half[a] = d[a].norm() / 2;
        b.axes.col(a) = d[a] / d[a].norm();
    }
    return b;
}

/// True if the box b and the axis-aligned box [lo, hi] share a point.
inline bool intersects(const oriented_box& b, const vec3& lo, const vec3& hi) {
    const vec3 c = (lo + hi) / 2, h = (hi - lo) / 2;
    const std::array<vec3, 8> pts = b.corners();
    auto separated_on = [&](const vec3& axis) {
        const real len = axis.norm();
        if (len < 1e-14) return false;  // parallel edges: covered by the face normals
        const vec3 n = axis / len;
        real mn = std::numeric_limits<real>::max(), mx = -mn;
        for (const auto& p : pts) {
            const real s = n.dot(p);
            mn = std::min(mn, s);
            mx = std::max(mx, s);
        }
        const real r = h.x() * std::abs(n.x()) + h.y() * std::abs(n.y()) + h.z() * std::abs(n.z());
        const real m = n.dot(c);
        return mx < m - r || mn > m + r;
    };
    const mat3 I = mat3::Identity();
    for (int a = 0; a < 3; ++a)
        if (separated_on(I.col(a)) || separated_on(b.axes.col(a))) return false;
    for (int a = 0; a < 3; ++a)
        for (int e = 0; e < 3; ++e)
            if (separated_on(I.col(a).cross(b.axes.col(e)))) return false;
    return true;
}

}  // namespace tellin::analysis
