// body/shapes.hpp: closest points, faces and signed distances of plates and cylinders.
#include <doctest/doctest.h>
#include <tellin/body/compound.hpp>
#include <tellin/core/random.hpp>

using namespace tellin;
using namespace tellin::body;

namespace {
// Independent answer: the distance from q to the solid, by dense sampling of its surface.
template <class S, class Sample>
real sampled_distance(const S&, const vec3& q, Sample&& sample, int n) {
    real best = 1e9;
    for (int a = 0; a <= n; ++a)
        for (int b = 0; b <= n; ++b)
            for (int f = 0; f < 6; ++f) best = std::min(best, (q - sample(f, real(a) / n, real(b) / n)).norm());
    return best;
}
}  // namespace

TEST_CASE("plate: closest point, face and signed distance") {
    const plate p(vec3(0.5e-3, 7.5e-3, 7.5e-3));
    auto s = p.closest(vec3(1.5e-3, 0, 0));
    CHECK(s.distance == doctest::Approx(1e-3));
    CHECK(s.face == 0);
    CHECK(s.normal.isApprox(vec3::UnitX()));
    s = p.closest(vec3(-0.7e-3, 1e-3, 2e-3));
    CHECK(s.face == 1);
    CHECK(s.distance == doctest::Approx(0.2e-3));
    s = p.closest(vec3(0, 8e-3, 0));  // tip end
    CHECK(s.face == 2);
    s = p.closest(vec3(0.1e-3, 0, 0));  // inside, nearest the +x face
    CHECK(s.distance == doctest::Approx(-0.4e-3));
    CHECK(s.face == 0);
    // corner region against sampling
    rng g(2);
    const vec3 h = p.half;
    auto sample = [&](int f, real a, real b) {
        vec3 q;
        const int axis = f / 2, u = (axis + 1) % 3, w = (axis + 2) % 3;
        q[axis] = (f % 2 ? -1 : 1) * h[axis];
        q[u] = (2 * a - 1) * h[u];
        q[w] = (2 * b - 1) * h[w];
        return q;
    };
    for (int t = 0; t < 30; ++t) {
        const vec3 q(g.uniform(-3e-3, 3e-3), g.uniform(-10e-3, 10e-3), g.uniform(-10e-3, 10e-3));
        if ((q.cwiseAbs() - h).maxCoeff() <= 0) continue;
        CHECK(p.closest(q).distance == doctest::Approx(sampled_distance(p, q, sample, 300)).epsilon(2e-2));
    }
}

TEST_CASE("cylinder: lateral, caps and rim") {
    const cylinder c(1e-3, 5e-3);
    auto s = c.closest(vec3(3e-3, 0, 0));
    CHECK(s.face == 0);
    CHECK(s.distance == doctest::Approx(2e-3));
    s = c.closest(vec3(0.5e-3, 0, 6e-3));
    CHECK(s.face == 1);
    CHECK(s.distance == doctest::Approx(1e-3));
    s = c.closest(vec3(0, 0.2e-3, -5.5e-3));
    CHECK(s.face == 2);
    s = c.closest(vec3(4e-3, 0, 9e-3));  // rim: distance to the circle edge
    CHECK(s.distance == doctest::Approx(5e-3));
    CHECK(s.normal.isApprox(vec3(0.6, 0, 0.8)));
    s = c.closest(vec3(0.9e-3, 0, 0));  // inside
    CHECK(s.distance == doctest::Approx(-0.1e-3));
}
