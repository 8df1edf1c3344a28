// core/parameters.hpp: the plugins' declared parameters (Hana-adapted, one
// table of help, unit and range) and the range check made from them.
#include <doctest/doctest.h>
#include <tellin/core/parameters.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/linear_spring_dashpot.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include <string>
#include <vector>

#include "support.hpp"

using namespace tellin;

// every plugin's table lists its adapted members in order
static_assert(is_described<plugins::hertz_viscoelastic::parameters>);
static_assert(is_described<plugins::linear_spring_dashpot::parameters>);
static_assert(is_described<plugins::mindlin_coulomb::parameters>);
static_assert(is_described<friction::frictionless::parameters>);
// a struct without a table, or not adapted, is not described
namespace {
struct bare {
    double x = 1;
};
}  // namespace
static_assert(!is_described<bare>);

TEST_CASE("value_range: open and closed ends") {
    constexpr value_range poisson{-1, 0.5, true, false};
    CHECK(poisson.contains(0.5));
    CHECK(poisson.contains(-0.999));
    CHECK_FALSE(poisson.contains(-1));
    CHECK_FALSE(poisson.contains(0.6));
    CHECK(poisson.text() == "(-1, 0.5]");
    CHECK(positive.text() == "(0, inf)");
    CHECK_FALSE(positive.contains(0));
    CHECK(non_negative.contains(0));
}

TEST_CASE("for_each_parameter visits the members in order with their table rows") {
    plugins::hertz_viscoelastic::parameters p{.youngs_modulus = 2e6};
    std::vector<std::string> names;
    for_each_parameter(p, [&](const parameter_info& info, auto& v) {
        names.emplace_back(info.name);
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, real>)
            if (info.name == "youngs_modulus") CHECK(v == 2e6);
    });
    CHECK(names == std::vector<std::string>{"youngs_modulus", "poisson_ratio", "dissipation", "clamp_attractive"});
    // the members are bound, not copied
    for_each_parameter(p, [](const parameter_info& info, auto& v) {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, real>)
            if (info.name == "dissipation") v = 0;
    });
    CHECK(p.dissipation == 0);
}

TEST_CASE("one valid range per parameter: each plugin's constructor refuses what its table refuses") {
    using H = plugins::hertz_viscoelastic;
    CHECK_NOTHROW(H({.poisson_ratio = 0.5}));
    CHECK_NOTHROW(H({.poisson_ratio = -0.99}));
    CHECK(test::message_of([] { H({.poisson_ratio = -1}); }) ==
          "hertz_viscoelastic: poisson_ratio = -1 is out of range (-1, 0.5] (Poisson ratio nu (eq. 2.1))");
    CHECK(test::message_of([] { H({.youngs_modulus = 0}); }).find("youngs_modulus = 0 is out of range (0, inf)") !=
          std::string::npos);
    CHECK_THROWS_AS(H({.dissipation = -1e-6}), input_error);
    using S = plugins::linear_spring_dashpot;
    CHECK_NOTHROW(S({.restitution = 1}));
    CHECK_THROWS_AS(S({.restitution = 0}), input_error);
    CHECK_THROWS_AS(S({.stiffness = -1}), input_error);
    // mindlin's spelling is mu, the paper's symbol
    CHECK(test::message_of([] { plugins::mindlin_coulomb({.friction_coefficient = -0.1}); })
              .find("mindlin_coulomb: mu = -0.1 is out of range [0, inf)") == 0);
}
