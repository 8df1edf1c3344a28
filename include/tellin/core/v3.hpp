#pragma once
// A plain 3-vector for the contact kernels, over a scalar or a SIMD batch.
//
// basic_v3<S> is three values of the contact arithmetic's scalar type S
// (core/simd.hpp): v3 = basic_v3<real> is one contact's vector, and
// basic_v3<real_batch> a register of contacts' vectors, one component per
// register. It spells the few members of Eigen's API that contact policies
// use (x(), dot, cross, squaredNorm, norm, Zero), so that a policy written as
// a template over its vector type compiles for Eigen's vec3 (serial code),
// v3 and the batched vector (kernels). Eigen's vectors are not used inside
// kernels: GCC copies them through memory there.
#include <tellin/core/simd.hpp>
#include <tellin/core/types.hpp>

#include <cmath>
#include <type_traits>

namespace tellin {

template <lane_scalar S>
struct basic_v3 {
    using scalar = S;
    S x_ = S(0), y_ = S(0), z_ = S(0);

    TELLIN_INLINE static basic_v3 Zero() { return {S(0), S(0), S(0)}; }
    [[nodiscard]] TELLIN_INLINE S x() const { return x_; }
    [[nodiscard]] TELLIN_INLINE S y() const { return y_; }
    [[nodiscard]] TELLIN_INLINE S z() const { return z_; }
    [[nodiscard]] TELLIN_INLINE S dot(const basic_v3& b) const { return x_ * b.x_ + y_ * b.y_ + z_ * b.z_; }
    [[nodiscard]] TELLIN_INLINE S squaredNorm() const { return dot(*this); }
    [[nodiscard]] TELLIN_INLINE S norm() const { return simd::sqrt(squaredNorm()); }
    [[nodiscard]] TELLIN_INLINE basic_v3 cross(const basic_v3& b) const {
        return {y_ * b.z_ - z_ * b.y_, z_ * b.x_ - x_ * b.z_, x_ * b.y_ - y_ * b.x_};
    }
    TELLIN_INLINE basic_v3& operator+=(const basic_v3& b) { return *this = {x_ + b.x_, y_ + b.y_, z_ + b.z_}; }
    TELLIN_INLINE basic_v3& operator-=(const basic_v3& b) { return *this = {x_ - b.x_, y_ - b.y_, z_ - b.z_}; }
    TELLIN_INLINE basic_v3& operator*=(const S& s) { return *this = {x_ * s, y_ * s, z_ * s}; }
};
using v3 = basic_v3<real>;

// Scalars are taken as std::type_identity_t<S>, so that a real multiplies a
// batched vector (broadcast) as it does a v3.
template <class S>
TELLIN_INLINE basic_v3<S> operator+(const basic_v3<S>& a, const basic_v3<S>& b) {
    return {a.x_ + b.x_, a.y_ + b.y_, a.z_ + b.z_};
}
template <class S>
TELLIN_INLINE basic_v3<S> operator-(const basic_v3<S>& a, const basic_v3<S>& b) {
    return {a.x_ - b.x_, a.y_ - b.y_, a.z_ - b.z_};
}
template <class S>
TELLIN_INLINE basic_v3<S> operator-(const basic_v3<S>& a) {
    return {-a.x_, -a.y_, -a.z_};
}
template <class S>
TELLIN_INLINE basic_v3<S> operator*(const basic_v3<S>& a, const std::type_identity_t<S>& s) {
    return {a.x_ * s, a.y_ * s, a.z_ * s};
}
template <class S>
TELLIN_INLINE basic_v3<S> operator*(const std::type_identity_t<S>& s, const basic_v3<S>& a) {
    return a * s;
}
template <class S>
TELLIN_INLINE basic_v3<S> operator/(const basic_v3<S>& a, const std::type_identity_t<S>& s) {
    return a * (S(1) / s);
}

template <class S>
TELLIN_INLINE basic_v3<S> select(const mask_t<S>& c, const basic_v3<S>& a, const basic_v3<S>& b) {
    return {simd::select(c, a.x_, b.x_), simd::select(c, a.y_, b.y_), simd::select(c, a.z_, b.z_)};
}
template <class S>
TELLIN_INLINE basic_v3<S> masked(const mask_t<S>& c, const basic_v3<S>& a) {
    return select(c, a, basic_v3<S>::Zero());
}
TELLIN_INLINE v3 select(bool c, const v3& a, const v3& b) { return select<real>(c, a, b); }
TELLIN_INLINE v3 masked(bool c, const v3& a) { return masked<real>(c, a); }
template <class M>
TELLIN_INLINE empty select(const M&, empty, empty) {
    return {};
}

/// The scalar type of a vector type: real for vec3 and v3, S for basic_v3<S>.
template <class V>
struct scalar_of {
    using type = real;
};
template <class S>
struct scalar_of<basic_v3<S>> {
    using type = S;
};
template <class V>
using scalar_of_t = typename scalar_of<V>::type;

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
/// Elements i .. i + lanes - 1 of an array of Eigen vectors as one batched
/// vector (a transposition through the stack), and back.
template <lane_scalar S>
TELLIN_INLINE basic_v3<S> load_v3_lanes(const vec3* a, std::size_t i) {
    if constexpr (std::is_same_v<S, real>) {
        return load_v3(a, i);
    } else {
        constexpr std::size_t w = lanes_v<S>;
        alignas(64) real c[3][w];
        const real* p = a->data() + 3 * i;
        // one loop over the lanes, which GCC vectorises into permutations
        // of three loads (unrolled, it builds each lane by an insert)
#pragma omp simd
        for (std::size_t l = 0; l < w; ++l) {
            c[0][l] = p[3 * l];
            c[1][l] = p[3 * l + 1];
            c[2][l] = p[3 * l + 2];
        }
        return {S::load_aligned(c[0]), S::load_aligned(c[1]), S::load_aligned(c[2])};
    }
}
template <lane_scalar S>
TELLIN_INLINE void store_v3_lanes(vec3* a, std::size_t i, const basic_v3<S>& v) {
    if constexpr (std::is_same_v<S, real>) {
        store_v3(a, i, v);
    } else {
        constexpr std::size_t w = lanes_v<S>;
        alignas(64) real c[3][w];
        v.x_.store_aligned(c[0]);
        v.y_.store_aligned(c[1]);
        v.z_.store_aligned(c[2]);
        real* p = a->data() + 3 * i;
#pragma omp simd
        for (std::size_t l = 0; l < w; ++l) {
            p[3 * l] = c[0][l];
            p[3 * l + 1] = c[1][l];
            p[3 * l + 2] = c[2][l];
        }
    }
}
/// Three rows of reals (components), lanes from index t, as one batched vector, and back.
template <lane_scalar S>
TELLIN_INLINE basic_v3<S> load_rows_v3(const real* x, const real* y, const real* z, std::size_t t) {
    return {simd::load_lanes<S>(x + t), simd::load_lanes<S>(y + t), simd::load_lanes<S>(z + t)};
}
template <lane_scalar S>
TELLIN_INLINE void store_rows_v3(real* x, real* y, real* z, std::size_t t, const basic_v3<S>& v) {
    simd::store_lanes(x + t, v.x_);
    simd::store_lanes(y + t, v.y_);
    simd::store_lanes(z + t, v.z_);
}
TELLIN_INLINE v3 to_v3(const vec3& a) { return {a.x(), a.y(), a.z()}; }
TELLIN_INLINE vec3 to_vec3(const v3& a) { return {a.x_, a.y_, a.z_}; }
/// A vector broadcast to every lane.
template <lane_scalar S>
TELLIN_INLINE basic_v3<S> broadcast(const v3& a) {
    return {S(a.x_), S(a.y_), S(a.z_)};
}
TELLIN_INLINE empty load_v3(const empty*, std::size_t) { return {}; }
TELLIN_INLINE void store_v3(empty*, std::size_t, empty) {}
template <lane_scalar S>
TELLIN_INLINE empty load_v3_lanes(const empty*, std::size_t) {
    return {};
}
template <lane_scalar S>
TELLIN_INLINE void store_v3_lanes(empty*, std::size_t, empty) {}

/// The kernel-side type of a per-contact state for scalar type S:
/// vec3 -> basic_v3<S>, others as is.
template <class H, class S = real>
struct kernel_state {
    using type = H;
};
template <class S>
struct kernel_state<vec3, S> {
    using type = basic_v3<S>;
};
template <class H, class S = real>
using kernel_state_t = typename kernel_state<H, S>::type;

}  // namespace tellin
