#pragma once
// The neutral friction policy: no tangential force, no history, and a scene
// whose interaction classes are all frictionless integrates no rotation.
#include <tellin/contact/concepts.hpp>
#include <tellin/core/parameters.hpp>

#include <boost/hana/adapt_struct.hpp>

#include <array>
#include <type_traits>

namespace tellin::friction {

struct frictionless {
    static constexpr const char* name = "frictionless";
    static constexpr bool has_friction = false;
    using history_type = empty;
    struct parameters {
        static constexpr std::array<parameter_info, 0> info{};
    };
    parameters params{};

    template <class V>
    TELLIN_INLINE V tangential(const basic_normal_force<scalar_of_t<V>>&, const basic_contact_frame<V>&,
                               const std::type_identity_t<V>&, real, empty&) const {
        return V::Zero();
    }
};

}  // namespace tellin::friction

BOOST_HANA_ADAPT_STRUCT(tellin::friction::frictionless::parameters);
static_assert(tellin::is_described<tellin::friction::frictionless::parameters>);
