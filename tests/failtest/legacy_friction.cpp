// A friction law written for plugin API 1 (tangential() for vec3 and v3
// only) is refused with a sentence saying that it is now a template over the
// vector type, its scalar included.
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

#include <type_traits>

struct my_friction {
    static constexpr const char* name = "mine";
    static constexpr bool has_friction = true;
    using history_type = tellin::empty;
    struct parameters {};
    template <class V>
#ifdef TELLIN_FAILTEST_ERROR
    V tangential(const tellin::normal_force& fn, const tellin::basic_contact_frame<V>&, const std::type_identity_t<V>& v_t,
                 tellin::real, tellin::empty&) const {
        return v_t * (-fn.damping);
    }
#else
    V tangential(const tellin::basic_normal_force<tellin::scalar_of_t<V>>& fn, const tellin::basic_contact_frame<V>&,
                 const std::type_identity_t<V>& v_t, tellin::real, tellin::empty&) const {
        return v_t * (-fn.damping);
    }
#endif
};
using model = tellin::contact_model<tellin::plugins::hertz_viscoelastic, my_friction>;
static_assert(sizeof(model) > 0);
int main() {}
