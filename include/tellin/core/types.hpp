#pragma once
// Basic value types shared by every tellin header: 3-vectors over Eigen/Core,
// particle ids, and the empty state type that "no state" policies store.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <type_traits>

// Contact-law and friction functions are called inside vectorised loops
// over contacts: they must be inlined there for the loop to vectorise.
#if defined(__GNUC__)
#define TELLIN_INLINE [[gnu::always_inline]] inline
#else
#define TELLIN_INLINE inline
#endif

namespace tellin {

using real = double;
using vec3 = Eigen::Matrix<real, 3, 1>;
using mat3 = Eigen::Matrix<real, 3, 3>;
using particle_id = std::uint64_t;
using index_t = std::int32_t;

/// The state of a policy that needs none. Stored with [[no_unique_address]]
/// it occupies no bytes, and arrays of it are never allocated.
struct empty {
    friend constexpr bool operator==(empty, empty) { return true; }
};

/// Per-component select, so that branch-free code stays branch-free.
TELLIN_INLINE vec3 select(bool c, const vec3& a, const vec3& b) {
    return vec3(c ? a.x() : b.x(), c ? a.y() : b.y(), c ? a.z() : b.z());
}
TELLIN_INLINE empty select(bool, empty, empty) { return {}; }

template <class T>
inline constexpr bool is_empty_state_v = std::is_same_v<T, empty>;

/// When a loop is worth a parallel region: loops over fewer than min_items
/// items run on one thread, since a region costs more than it saves on small
/// scenes (and stalls badly when the machine is oversubscribed). A setting
/// of the scene (config.parallel) and of the neighbour list, passed to the
/// helpers they call; min_items = 0 threads every loop (the tests' check of
/// thread-count independence). Results do not depend on it.
struct parallel_policy {
    std::size_t min_items = 4096;
    [[nodiscard]] bool worth(std::size_t n) const { return n >= min_items; }
    /// The same for loops over contacts, each worth about eight simple items.
    [[nodiscard]] bool worth_contacts(std::size_t m) const { return worth(8 * m); }
};

/// v.assign(n, value), growing the capacity with headroom when it must
/// grow. Per-entry arrays are refilled at every list rebuild with a count
/// that creeps up as a bed settles; a plain assign reallocates to the exact
/// count each time, and every fresh page then costs a fault.
template <class V>
void assign_with_headroom(V& v, std::size_t n, const typename V::value_type& value) {
    if (n > v.capacity()) v.reserve(n + n / 8);
    v.assign(n, value);
}

/// Axis-aligned box, used for domains, insertion regions and cell grids.
struct aabb {
    vec3 lo = vec3::Zero();
    vec3 hi = vec3::Zero();
    [[nodiscard]] bool contains(const vec3& p) const {
        return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    }
    [[nodiscard]] vec3 extent() const { return hi - lo; }
};

}  // namespace tellin
