// io/boundary_mesh.hpp: closed meshes of boxes and cylinders, planes cut to the domain.
#include <doctest/doctest.h>
#include <tellin/io/boundary_mesh.hpp>

#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

using namespace tellin;

namespace {
/// Volume enclosed by a closed mesh (divergence theorem): positive when every
/// triangle is counter-clockwise seen from outside.
double enclosed_volume(const io::triangle_mesh& m) {
    double v = 0;
    for (std::size_t t = 0; t < m.triangles(); ++t) {
        const vec3& a = m.vertex[m.triangle[3 * t]];
        const vec3& b = m.vertex[m.triangle[3 * t + 1]];
        const vec3& c = m.vertex[m.triangle[3 * t + 2]];
        v += a.dot(b.cross(c)) / 6;
    }
    return v;
}

double polygon_area(const std::vector<vec3>& p) {
    vec3 a = vec3::Zero();
    for (std::size_t k = 1; k + 1 < p.size(); ++k) a += (p[k] - p[0]).cross(p[k + 1] - p[0]) / 2;
    return a.norm();
}
}  // namespace

TEST_CASE("boundary mesh: boxes and cylinders enclose their volume outward; planes cut the domain box exactly") {
    io::triangle_mesh box;
    const mat3 rot = Eigen::AngleAxis<double>(0.7, vec3(1, 2, 3).normalized()).toRotationMatrix();
    io::add_box(box, vec3(0.3, -0.2, 1.0), rot, vec3(0.5e-3, 7.5e-3, 7.5e-3), 4);
    CHECK(box.triangles() == 12);
    CHECK(enclosed_volume(box) == doctest::Approx(8 * 0.5e-3 * 7.5e-3 * 7.5e-3).epsilon(1e-9));
    for (auto id : box.boundary) CHECK(id == 4);
    io::triangle_mesh cyl;
    io::add_cylinder(cyl, vec3(1, 1, 1), rot, 1e-3, 5e-3, 0, 24);
    // a 24-gon prism: (N/2) r^2 sin(2 pi / N) x height
    CHECK(enclosed_volume(cyl) == doctest::Approx(12 * 1e-6 * std::sin(2 * std::numbers::pi / 24) * 10e-3).epsilon(1e-9));
    const vec3 lo(0, 0, 0), hi(1, 1, 1);
    const auto square = io::plane_in_box(vec3(0, 0, 0.25), vec3::UnitZ(), lo, hi);
    CHECK(square.size() == 4);
    CHECK(polygon_area(square) == doctest::Approx(1.0));
    const auto face = io::plane_in_box(lo, vec3::UnitX(), lo, hi);  // a wall on the box's own face
    CHECK(face.size() == 4);
    CHECK(polygon_area(face) == doctest::Approx(1.0));
    // x + y + z = 1.5 cuts the unit cube in a regular hexagon of side sqrt(2)/2
    const auto hexagon = io::plane_in_box(vec3(0.5, 0.5, 0.5), vec3(1, 1, 1).normalized(), lo, hi);
    CHECK(hexagon.size() == 6);
    CHECK(polygon_area(hexagon) == doctest::Approx(3 * std::sqrt(3.0) / 2 * 0.5));
    CHECK(io::plane_in_box(vec3(0, 0, 2), vec3::UnitZ(), lo, hi).empty());
}
