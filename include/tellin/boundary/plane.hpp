#pragma once
// An infinite plane wall: the half-space (x - point) . normal >= 0 holds the
// particles. A wall may translate with a prescribed constant velocity
// (velocity is used in the relative contact velocity and moves `point`).
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <string>
#include <vector>

namespace tellin::boundary {

struct plane {
    vec3 point = vec3::Zero();
    vec3 normal = vec3::UnitZ();  // unit, pointing into the particle region
    vec3 velocity = vec3::Zero();
    std::string name = "wall";

    plane() = default;
    plane(const vec3& p, const vec3& n, std::string nm = "wall", const vec3& vel = vec3::Zero())
        : point(p), normal(n.normalized()), velocity(vel), name(std::move(nm)) {
        if (!(n.norm() > 0)) fail("plane '{}' has a zero normal", name);
    }
    /// Signed distance of a point from the plane (> 0 inside the region).
    [[nodiscard]] real distance(const vec3& x) const { return (x - point).dot(normal); }
    void advance(real dt) { point += velocity * dt; }
};

/// A rectangular container open at the top: bottom z = lo.z and four side
/// walls, all facing inwards. With `closed_top` a lid at hi.z is added.
inline std::vector<plane> box_container(const aabb& box, bool closed_top = false) {
    if (!((box.hi.array() > box.lo.array()).all()))
        fail("container box must have hi > lo in every direction (got lo = ({}, {}, {}), hi = ({}, {}, {}))",
             box.lo.x(), box.lo.y(), box.lo.z(), box.hi.x(), box.hi.y(), box.hi.z());
    std::vector<plane> w{
        plane(box.lo, vec3::UnitZ(), "bottom"), plane(box.lo, vec3::UnitX(), "x_lo"),
        plane(box.hi, -vec3::UnitX(), "x_hi"),  plane(box.lo, vec3::UnitY(), "y_lo"),
        plane(box.hi, -vec3::UnitY(), "y_hi"),
    };
    if (closed_top) w.emplace_back(box.hi, -vec3::UnitZ(), "top");
    return w;
}

}  // namespace tellin::boundary
