// A contact law written for plugin API 1 (normal() over real only) is
// refused with a sentence saying that normal() is now a template over the
// scalar type, rather than with the concept's substitution trace.
#include <tellin/friction/frictionless.hpp>
#include <tellin/scene/scene.hpp>

#include <type_traits>

struct my_law {
    static constexpr const char* name = "mine";
    struct parameters {};
#ifdef TELLIN_FAILTEST_ERROR
    [[nodiscard]] tellin::normal_force normal(tellin::real xi, tellin::real, tellin::real, tellin::real) const {
        tellin::normal_force f;
        f.elastic = f.total = 100 * xi;
        return f;
    }
#else
    template <tellin::lane_scalar S>
    [[nodiscard]] tellin::basic_normal_force<S> normal(S xi, std::type_identity_t<S>, std::type_identity_t<S>,
                                                       std::type_identity_t<S>) const {
        tellin::basic_normal_force<S> f;
        f.elastic = f.total = 100 * xi;
        return f;
    }
#endif
    [[nodiscard]] tellin::real elastic_energy(tellin::real xi, tellin::real, tellin::real) const { return 50 * xi * xi; }
    [[nodiscard]] tellin::real collision_time(tellin::real, tellin::real m, tellin::real) const { return 3.14 * m; }
};
using model = tellin::contact_model<my_law>;
static_assert(sizeof(model) > 0);
int main() {}
