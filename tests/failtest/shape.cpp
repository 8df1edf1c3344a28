// A body part whose shape is not a Shape (no closest point) is refused.
#include <tellin/body/compound.hpp>

struct sphere_without_closest {
    static constexpr int face_count = 1;
    static constexpr std::array<const char*, 1> face_names{"surface"};
    tellin::real radius = 1e-3;
    [[nodiscard]] tellin::real bounding_radius() const { return radius; }
#ifndef TELLIN_FAILTEST_ERROR
    [[nodiscard]] tellin::body::surface_query closest(const tellin::vec3& q) const {
        const tellin::real d = q.norm();
        return {q / d, d - radius, 0};
    }
#endif
};
using ball = tellin::body::part<sphere_without_closest, tellin::body::fixed_motion>;
static_assert(sizeof(ball) > 0);
int main() {}
