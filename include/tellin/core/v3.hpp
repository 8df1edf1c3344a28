#pragma once
// A plain 3-vector for vectorised kernels.
//
// GCC does not vectorise loops whose bodies hold Eigen vectors (they are
// copied through memory and use SSE intrinsics internally), so the contact
// kernels compute in this aggregate of three doubles instead. It spells the
// few members of Eigen's API that contact policies use (x(), dot, cross,
// squaredNorm, norm, Zero), so a policy written as a template over its
// vector type compiles for both: Eigen's vec3 in serial code, v3 in kernels.
#include <tellin/core/types.hpp>

#include <cmath>

namespace tellin {

struct v3 {
    real x_ = 0, y_ = 0, z_ = 0;

    TELLIN_INLINE static v3 Zero() { return {0, 0, 0}; }
    [[nodiscard]] TELLIN_INLINE real x() const { return x_; }
    [[nodiscard]] TELLIN_INLINE real y() const { return y_; }
    [[nodiscard]] TELLIN_INLINE real z() const { return z_; }
    [[nodiscard]] TELLIN_INLINE real dot(const v3& b) const { return x_ * b.x_ + y_ * b.y_ + z_ * b.z_; }
    [[nodiscard]] TELLIN_INLINE real squaredNorm() const { return dot(*this); }
    [[nodiscard]] TELLIN_INLINE real norm() const { return std::sqrt(squaredNorm()); }
    [[nodiscard]] TELLIN_INLINE v3 cross(const v3& b) const {
        return {y_ * b.z_ - z_ * b.y_, z_ * b.x_ - x_ * b.z_, x_ * b.y_ - y_ * b.x_};
    }
    TELLIN_INLINE v3& operator+=(const v3& b) { return *this = {x_ + b.x_, y_ + b.y_, z_ + b.z_}; }
    TELLIN_INLINE v3& operator-=(const v3& b) { return *this = {x_ - b.x_, y_ - b.y_, z_ - b.z_}; }
    TELLIN_INLINE v3& operator*=(real s) { return *this = {x_ * s, y_ * s, z_ * s}; }
};

TELLIN_INLINE v3 operator+(const v3& a, const v3& b) { return {a.x_ + b.x_, a.y_ + b.y_, a.z_ + b.z_}; }
TELLIN_INLINE v3 operator-(const v3& a, const v3& b) { return {a.x_ - b.x_, a.y_ - b.y_, a.z_ - b.z_}; }
TELLIN_INLINE v3 operator-(const v3& a) { return {-a.x_, -a.y_, -a.z_}; }
TELLIN_INLINE v3 operator*(const v3& a, real s) { return {a.x_ * s, a.y_ * s, a.z_ * s}; }
TELLIN_INLINE v3 operator*(real s, const v3& a) { return a * s; }
TELLIN_INLINE v3 operator/(const v3& a, real s) { return a * (1 / s); }

TELLIN_INLINE v3 select(bool c, const v3& a, const v3& b) {
    return {c ? a.x_ : b.x_, c ? a.y_ : b.y_, c ? a.z_ : b.z_};
}
TELLIN_INLINE v3 masked(bool c, const v3& a) { return select(c, a, v3::Zero()); }

/// Element i of an array of Eigen vectors, indexed from the array's base so
/// that indirect loads become gathers (base + 3 i + c).
static_assert(sizeof(vec3) == 3 * sizeof(real), "vec3 arrays must be packed");
TELLIN_INLINE v3 load_v3(const vec3* a, std::size_t i) {
    const real* p = a->data();
    return {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
}
TELLIN_INLINE void store_v3(vec3* a, std::size_t i, const v3& v) {
    real* p = a->data();
    p[3 * i] = v.x_;
    p[3 * i + 1] = v.y_;
    p[3 * i + 2] = v.z_;
}
TELLIN_INLINE v3 to_v3(const vec3& a) { return {a.x(), a.y(), a.z()}; }
TELLIN_INLINE vec3 to_vec3(const v3& a) { return {a.x_, a.y_, a.z_}; }
TELLIN_INLINE empty load_v3(const empty*, std::size_t) { return {}; }
TELLIN_INLINE void store_v3(empty*, std::size_t, empty) {}

/// The kernel-side type of a per-contact state: vec3 -> v3, others as is.
template <class H>
struct kernel_state {
    using type = H;
};
template <>
struct kernel_state<vec3> {
    using type = v3;
};
template <class H>
using kernel_state_t = typename kernel_state<H>::type;

}  // namespace tellin
