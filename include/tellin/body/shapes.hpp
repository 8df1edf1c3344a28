#pragma once
// Rigid primitives in their own frame, each with a closest-point query that
// also names the face the contact lies on (for the per-face load breakdown).
//
//   plate    : box |q_d| <= half[d]; faces +x, -x, +y, -y, +z, -z
//   cylinder : capped cylinder along local z; faces lateral, top, bottom
//
// distance < 0 means the query point is inside the solid (deep overlap); the
// normal then points out through the nearest face, so a particle is pushed
// out the short way.
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <array>
#include <cmath>

namespace tellin::body {

struct surface_query {
    vec3 normal;    // unit, from the surface towards the query point (local frame)
    real distance;  // signed distance of the query point from the surface
    int face;
};

template <class S>
concept Shape = requires(const S& s, const vec3& q) {
    { s.closest(q) } -> std::same_as<surface_query>;
    { s.bounding_radius() } -> std::convertible_to<real>;
    { S::face_count } -> std::convertible_to<int>;
    { S::face_names[0] } -> std::convertible_to<const char*>;
};

struct plate {
    static constexpr int face_count = 6;
    static constexpr std::array<const char*, 6> face_names{"+x", "-x", "+y", "-y", "+z", "-z"};
    vec3 half = vec3(0.5e-3, 7.5e-3, 7.5e-3);  // half extents (m)

    plate() = default;
    explicit plate(const vec3& h) : half(h) {
        if (!(h.array() > 0).all()) fail("plate half extents must be > 0 (got {}, {}, {})", h.x(), h.y(), h.z());
    }

    [[nodiscard]] real bounding_radius() const { return half.norm(); }

    [[nodiscard]] surface_query closest(const vec3& q) const {
        const vec3 excess = q.cwiseAbs() - half;
        if ((excess.array() > 0).any()) {
            const vec3 c = q.cwiseMax(-half).cwiseMin(half);
            const vec3 d = q - c;
            const real dist = d.norm();
            int axis = 0;
            excess.maxCoeff(&axis);
            return {d / dist, dist, 2 * axis + (q[axis] < 0)};
        }
        int axis = 0;
        const real depth = -excess.maxCoeff(&axis);  // smallest penetration
        vec3 n = vec3::Zero();
        n[axis] = q[axis] < 0 ? -1 : 1;
        return {n, -depth, 2 * axis + (q[axis] < 0)};
    }
};

struct cylinder {
    static constexpr int face_count = 3;
    static constexpr std::array<const char*, 3> face_names{"lateral", "top", "bottom"};
    real radius = 1e-3;
    real half_height = 10e-3;

    cylinder() = default;
    cylinder(real r, real hh) : radius(r), half_height(hh) {
        require_positive("cylinder radius", r);
        require_positive("cylinder half height", hh);
    }

    [[nodiscard]] real bounding_radius() const { return std::hypot(radius, half_height); }

    [[nodiscard]] surface_query closest(const vec3& q) const {
        const real rho = std::hypot(q.x(), q.y());
        const vec3 radial = rho > 0 ? vec3(q.x() / rho, q.y() / rho, 0) : vec3::UnitX();
        const real dr = rho - radius;
        const real dz = std::abs(q.z()) - half_height;
        const vec3 axial(0, 0, q.z() < 0 ? -1 : 1);
        const int cap = q.z() < 0 ? 2 : 1;
        if (dr > 0 && dz > 0) {  // nearest the rim
            const vec3 d = dr * radial + dz * axial;
            const real dist = d.norm();
            return {d / dist, dist, dr >= dz ? 0 : cap};
        }
        if (dr > 0 || dz > 0) return dr > dz ? surface_query{radial, dr, 0} : surface_query{axial, dz, cap};
        return dr > dz ? surface_query{radial, dr, 0} : surface_query{axial, dz, cap};  // inside
    }
};

static_assert(Shape<plate> && Shape<cylinder>);

}  // namespace tellin::body
