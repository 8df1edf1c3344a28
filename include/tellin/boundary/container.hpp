#pragma once
// The container of a scene, a compile-time policy (the scene's fourth
// template argument):
//
//   boundary::none        no walls: the scene stores no wall, no wall contact
//                         and no wall history, and its step has no wall code
//                         (static_asserts in tests/unit/scene)
//   boundary::planes      a list of planes set at run time (a floor, an
//                         incline, a box plus a moving gate)
//   boundary::box<Lid>    the five faces of a box open at the top (six with
//                         Lid), each with its own friction if given
//
// A policy names two storage types: `walls<Friction>` (what the scene holds
// as `s.walls`) and `per_wall<T>` (one T per wall: contacts, references,
// saved histories). A box has its face count fixed, so loops over its faces
// have a compile-time trip count.
#include <tellin/boundary/plane.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdlib>
#include <optional>
#include <type_traits>
#include <vector>

namespace tellin::boundary {

/// No element of any type: the storage of a scene without walls. Its loops
/// run zero times; indexing it is never reached (a zero-length range).
template <class T>
struct empty_list {
    [[nodiscard]] static constexpr std::size_t size() { return 0; }
    [[nodiscard]] static constexpr bool empty() { return true; }
    [[nodiscard]] T* begin() { return nullptr; }
    [[nodiscard]] T* end() { return nullptr; }
    [[nodiscard]] const T* begin() const { return nullptr; }
    [[nodiscard]] const T* end() const { return nullptr; }
    [[noreturn]] T& operator[](std::size_t) const { std::abort(); }
    void resize(std::size_t n) const {
        if (n != 0) fail("a scene without walls (boundary::none) was given {} walls", n);
    }
};

/// The faces of a box, in the order of box_container (plane.hpp).
enum face : std::size_t { bottom = 0, x_lo, x_hi, y_lo, y_hi, top };

/// A box's faces and, per face, a friction of the scene's particle-wall law
/// type that replaces the scene's `friction_pw` on that face (none set: the
/// face uses the scene's).
template <class Friction, std::size_t Faces>
struct box_walls {
    static_assert(Faces == 5 || Faces == 6, "tellin::boundary::box_walls: a box has 5 faces (open top) or 6");
    static constexpr std::size_t face_count = Faces;
    std::array<plane, Faces> faces{};
    std::array<std::optional<Friction>, Faces> friction{};

    box_walls() = default;
    explicit box_walls(const aabb& box) { place(box); }

    /// Faces on the sides of `box`, facing inwards (their velocities reset).
    void place(const aabb& box) {
        const auto planes = box_container(box, Faces == 6);
        for (std::size_t f = 0; f < Faces; ++f) faces[f] = planes[f];
        placed_ = true;
    }
    [[nodiscard]] bool placed() const { return placed_; }

    [[nodiscard]] static constexpr std::size_t size() { return Faces; }
    [[nodiscard]] static constexpr bool empty() { return false; }
    [[nodiscard]] plane& operator[](std::size_t f) { return faces[f]; }
    [[nodiscard]] const plane& operator[](std::size_t f) const { return faces[f]; }
    [[nodiscard]] auto begin() { return faces.begin(); }
    [[nodiscard]] auto end() { return faces.end(); }
    [[nodiscard]] auto begin() const { return faces.begin(); }
    [[nodiscard]] auto end() const { return faces.end(); }

private:
    bool placed_ = false;
};

/// A fixed-size list that refuses another size (std::array with the
/// vector's resize, so that the scene treats every policy alike).
template <class T, std::size_t N>
struct fixed_list : std::array<T, N> {
    void resize(std::size_t n) const {
        if (n != N) fail("a box container has {} faces, not {}", N, n);
    }
};

struct none {
    static constexpr bool has_walls = false;
    template <class Friction>
    using walls = empty_list<plane>;
    template <class T>
    using per_wall = empty_list<T>;
};

struct planes {
    static constexpr bool has_walls = true;
    template <class Friction>
    using walls = std::vector<plane>;
    template <class T>
    using per_wall = std::vector<T>;
};

template <bool Lid = false>
struct box {
    static constexpr bool has_walls = true;
    static constexpr std::size_t face_count = Lid ? 6 : 5;
    template <class Friction>
    using walls = box_walls<Friction, face_count>;
    template <class T>
    using per_wall = fixed_list<T, face_count>;
};

template <class C>
concept Container = requires {
    { C::has_walls } -> std::convertible_to<bool>;
    typename C::template walls<empty>;
    typename C::template per_wall<int>;
};

/// The friction of wall w: its own (a box face with one set) or the scene's.
template <class Walls, class Friction>
[[nodiscard]] const Friction& friction_of(const Walls& walls, std::size_t w, const Friction& scene_wide) {
    if constexpr (requires { walls.friction[w].has_value(); })
        return walls.friction[w] ? *walls.friction[w] : scene_wide;
    else
        return scene_wide;
}

/// Whether the walls are ready for a step (a box must be placed).
template <class Walls>
void check_placed(const Walls& walls) {
    if constexpr (requires { walls.placed(); })
        if (!walls.placed())
            fail("the scene's box container was never placed: call s.walls.place(box) (boundary/container.hpp)");
}

}  // namespace tellin::boundary
