#pragma once
// The scene's solid boundaries as one triangle mesh, so that a snapshot shows
// the container walls and the rigid bodies' parts beside the particles (in
// ParaView through the XDMF sidecar, in Python from /boundaries).
//
//   walls    each plane clipped to the scene's domain box: a convex polygon,
//            fanned into triangles;
//   plates   12 triangles of the box |q_d| <= half[d] in the part's frame;
//   cylinders `sides`-gon prism with caps, along the part's local z.
//
// Every triangle carries the boundary index of the contacts
// (/contacts/boundary/boundary): walls 0..W-1, then the body parts in order.
#include <tellin/core/types.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

namespace tellin::io {

struct triangle_mesh {
    std::vector<vec3> vertex;
    std::vector<index_t> triangle;   // 3 vertex indices per triangle
    std::vector<index_t> boundary;   // per triangle
    std::vector<std::string> names;  // per boundary index

    [[nodiscard]] std::size_t triangles() const { return boundary.size(); }

    void add_triangle(index_t a, index_t b, index_t c, index_t id) {
        triangle.insert(triangle.end(), {a, b, c});
        boundary.push_back(id);
    }
    /// A convex polygon (vertices in order around it), fanned from its first.
    void add_polygon(const std::vector<vec3>& poly, index_t id) {
        const index_t first = index_t(vertex.size());
        vertex.insert(vertex.end(), poly.begin(), poly.end());
        for (std::size_t k = 1; k + 1 < poly.size(); ++k)
            add_triangle(first, first + index_t(k), first + index_t(k + 1), id);
    }
};

/// The box |q_d| <= half[d] placed at (origin, rotation).
inline void add_box(triangle_mesh& m, const vec3& origin, const mat3& rotation, const vec3& half, index_t id) {
    auto corner = [&](int sx, int sy, int sz) {
        return vec3(origin + rotation * vec3(sx * half.x(), sy * half.y(), sz * half.z()));
    };
    // each face as a quad, counter-clockwise seen from outside
    const std::array<std::array<std::array<int, 3>, 4>, 6> faces{{
        {{{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}}},
        {{{-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}}},
        {{{-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}}},
        {{{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}}},
        {{{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}},
        {{{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1}}},
    }};
    for (const auto& f : faces) {
        std::vector<vec3> quad;
        for (const auto& c : f) quad.push_back(corner(c[0], c[1], c[2]));
        m.add_polygon(quad, id);
    }
}

/// A capped cylinder of `radius` along local z over |z| <= half_height.
inline void add_cylinder(triangle_mesh& m, const vec3& origin, const mat3& rotation, real radius, real half_height,
                         index_t id, int sides = 24) {
    std::vector<vec3> top, bottom;
    for (int k = 0; k < sides; ++k) {
        const real a = 2 * std::numbers::pi * k / sides;
        const vec3 r(radius * std::cos(a), radius * std::sin(a), 0);
        top.push_back(origin + rotation * (r + vec3(0, 0, half_height)));
        bottom.push_back(origin + rotation * (r - vec3(0, 0, half_height)));
    }
    for (int k = 0; k < sides; ++k) {
        const int j = (k + 1) % sides;
        m.add_polygon({bottom[k], bottom[j], top[j], top[k]}, id);
    }
    m.add_polygon(top, id);
    std::reverse(bottom.begin(), bottom.end());
    m.add_polygon(bottom, id);
}

/// The plane {x : (x - point) . normal = 0} inside the box [lo, hi]: the
/// convex polygon where it cuts the box's edges, in order around its centre
/// (empty if it misses the box).
inline std::vector<vec3> plane_in_box(const vec3& point, const vec3& normal, const vec3& lo, const vec3& hi) {
    std::vector<vec3> pts;
    auto corner = [&](int c) {
        return vec3(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
    };
    auto add_unique = [&](const vec3& p) {
        for (const auto& q : pts)
            if ((q - p).norm() <= 1e-12 * (1 + (hi - lo).norm())) return;
        pts.push_back(p);
    };
    for (int a = 0; a < 8; ++a)
        for (int axis = 0; axis < 3; ++axis) {
            const int b = a | (1 << axis);
            if (b == a) continue;  // each of the 12 edges once: from the corner with that bit clear
            const vec3 pa = corner(a), pb = corner(b);
            const real da = (pa - point).dot(normal), db = (pb - point).dot(normal);
            if (da == 0) add_unique(pa);
            if (db == 0) add_unique(pb);
            if ((da < 0 && db > 0) || (da > 0 && db < 0)) add_unique(pa + (pb - pa) * (da / (da - db)));
        }
    if (pts.size() < 3) return {};
    vec3 centre = vec3::Zero();
    for (const auto& p : pts) centre += p / real(pts.size());
    const vec3 n = normal.normalized();
    const vec3 u = (pts[0] - centre).normalized(), v = n.cross(u);
    std::sort(pts.begin(), pts.end(), [&](const vec3& p, const vec3& q) {
        return std::atan2((p - centre).dot(v), (p - centre).dot(u)) <
               std::atan2((q - centre).dot(v), (q - centre).dot(u));
    });
    return pts;
}

/// Walls (clipped to the domain) and body parts of a scene, numbered as its
/// boundary contacts (a scene type without walls or bodies has none).
template <class Scene>
triangle_mesh boundary_mesh(const Scene& s) {
    triangle_mesh m;
    index_t id = 0;
    if constexpr (requires {
                      s.walls;
                      s.config.domain.lo;
                  })
        for (const auto& w : s.walls) {
            m.names.push_back(w.name);
            m.add_polygon(plane_in_box(w.point, w.normal, s.config.domain.lo, s.config.domain.hi), id++);
        }
    if constexpr (requires { s.bodies; })
        std::apply(
            [&](const auto&... body) {
                (std::apply(
                     [&](const auto&... part) {
                         (([&] {
                              using S = typename std::decay_t<decltype(part)>::shape_type;
                              m.names.push_back(part.name);
                              if constexpr (requires { part.shape.half; })
                                  add_box(m, part.origin, part.rotation, part.shape.half, id);
                              else if constexpr (requires {
                                                     part.shape.radius;
                                                     part.shape.half_height;
                                                 })
                                  add_cylinder(m, part.origin, part.rotation, part.shape.radius, part.shape.half_height,
                                               id);
                              else
                                  static_assert(sizeof(S) == 0, "boundary_mesh: a shape without a mesh");
                              ++id;
                          }()),
                          ...);
                     },
                     body.parts),
                 ...);
            },
            s.bodies);
    return m;
}

}  // namespace tellin::io
