// A friction law that does not name its history type is refused with a
// message saying so (tellin::empty for none).
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

struct my_friction {
    static constexpr const char* name = "mine";
    static constexpr bool has_friction = false;
#ifndef TELLIN_FAILTEST_ERROR
    using history_type = tellin::empty;
#endif
    struct parameters {};
    template <class V>
    V tangential(const tellin::basic_normal_force<tellin::scalar_of_t<V>>&, const tellin::basic_contact_frame<V>&,
                 const std::type_identity_t<V>&, tellin::real, tellin::empty&) const {
        return V::Zero();
    }
};
using model = tellin::contact_model<tellin::plugins::hertz_viscoelastic, my_friction>;
static_assert(sizeof(model) > 0);
int main() {}
