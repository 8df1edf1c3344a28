// app/parameters.hpp: declared parameters as options (one spelling, the
// table's range), old spellings accepted with a warning, and keys declared
// after runs were made kept out of those runs' identities at their defaults.
#include <doctest/doctest.h>
#include <tellin/app/parameters.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

#include <boost/hana/adapt_struct.hpp>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "support.hpp"

using namespace tellin;

namespace {
struct toy {
    plugins::hertz_viscoelastic::parameters law{};
    plugins::mindlin_coulomb::parameters friction{}, wall_friction{};
    double period = 0.5;
};

/// Parse args into a fresh toy; returns the options' identity text.
std::string parse(toy& c, std::vector<std::string> args, bool with_later_key = true) {
    app::options opt("toy", "toy");
    app::add_parameters(opt, c.law, "contact.{}");
    app::add_parameters(opt, c.friction, "contact.{}");
    app::add_parameters(opt, c.wall_friction, "contact.wall_{}");
    opt.add("stroke.period", c.period, "T", 0, 100);
    opt.alias("E", "contact.youngs_modulus");
    if (with_later_key) opt.added_later({"contact.clamp_attractive"});
    std::vector<char*> argv{const_cast<char*>("toy")};
    for (auto& a : args) argv.push_back(a.data());
    if (!opt.parse(int(argv.size()), argv.data())) throw std::logic_error("options::parse asked to exit");
    return opt.canonical_text(app::key_role::result);
}
}  // namespace

TEST_CASE("add_parameters: one key per member, spelled by the table, bound to the struct") {
    toy c;
    parse(c, {"--contact.youngs_modulus", "2e6", "--contact.mu", "0.3", "--contact.wall_mu", "0.1"});
    CHECK(c.law.youngs_modulus == 2e6);
    CHECK(c.friction.friction_coefficient == 0.3);
    CHECK(c.wall_friction.friction_coefficient == 0.1);
    CHECK(c.law.poisson_ratio == plugins::hertz_viscoelastic::parameters{}.poisson_ratio);  // the plugin's default
}

TEST_CASE("add_parameters: the table's range, open ends included, refuses a value naming key and range") {
    toy c;
    CHECK(test::message_of([&] { parse(c, {"--contact.poisson_ratio", "-1"}); }) ==
          "contact.poisson_ratio = -1 is out of range (-1, 0.5] (Poisson ratio nu (eq. 2.1))");
    toy d;
    CHECK_NOTHROW(parse(d, {"--contact.poisson_ratio", "0.5"}));
    CHECK(test::message_of([&] { parse(d, {"--contact.wall_mu", "-0.2"}); }).find("contact.wall_mu = -0.2") == 0);
}

TEST_CASE("an old spelling sets the new key, warns, and never enters the identity") {
    toy a, b;
    const std::string old_spelling = parse(a, {"--E", "3e6"});
    const std::string new_spelling = parse(b, {"--contact.youngs_modulus", "3e6"});
    CHECK(a.law.youngs_modulus == 3e6);
    CHECK(old_spelling == new_spelling);
    CHECK(old_spelling.find("E =") == std::string::npos);
    // the new spelling wins over the old when both are given
    toy c;
    parse(c, {"--E", "3e6", "--contact.youngs_modulus", "4e6"});
    CHECK(c.law.youngs_modulus == 4e6);
}

TEST_CASE("a key declared after runs were made: absent from the identity at its default, present otherwise") {
    toy a, b, c;
    const std::string at_default = parse(a, {});
    CHECK(at_default.find("contact.clamp_attractive") == std::string::npos);
    // the identity is then the one of a program that never had the key
    CHECK(at_default == "contact.dissipation = 1.63e-05\ncontact.mu = 0.4\ncontact.poisson_ratio = 0.34\n"
                        "contact.wall_mu = 0.4\ncontact.youngs_modulus = 1000000\nstroke.period = 0.5\n");
    const std::string changed = parse(b, {"--contact.clamp_attractive", "false"});
    CHECK(changed.find("contact.clamp_attractive = false") != std::string::npos);
    // without added_later the key is always there
    CHECK(parse(c, {}, false).find("contact.clamp_attractive = true") != std::string::npos);
}

TEST_CASE("to_toml(under): the effective configuration as one table of a results file") {
    toy c;
    app::options opt("toy", "toy");
    app::add_parameters(opt, c.law, "contact.{}");
    app::add_parameters(opt, c.friction, "contact.{}");
    opt.add("stroke.period", c.period, "T", 0, 100);
    const toml::table t = toml::parse("complete = true\n" + opt.to_toml("config"));
    CHECK(t["complete"].value<bool>() == true);  // keys before the table stay at the root
    CHECK(t["config"]["contact"]["mu"].value<double>() == 0.4);
    CHECK(t["config"]["contact"]["clamp_attractive"].value<bool>() == true);
    CHECK(t["config"]["stroke"]["period"].value<double>() == 0.5);
}

namespace {
/// A scenario's configuration whose table gives each key its role.
struct staged_case {
    double mass = 1e-3;       // changes the run, not the prepared state
    double density = 1050;    // changes the prepared state too
    int cycles = 3;           // how far the run goes
    std::string out = "runs";  // where
    plugins::mindlin_coulomb::parameters friction{};
    static constexpr std::array info{
        parameter_info{"mass", "swimmer mass", "kg", positive, "swimmer.mass", parameter_role::run_result},
        parameter_info{"density", "particle density", "kg/m^3", positive, "particles.density"},
        parameter_info{"cycles", "cycles", "1", {0, 100}, "stroke.cycles", parameter_role::extent},
        parameter_info{"out", "output directory", "", {}, "out", parameter_role::operational},
        parameter_info{"friction", "friction", "", {}, "contact.{}"},
    };
};
}  // namespace
BOOST_HANA_ADAPT_STRUCT(staged_case, mass, density, cycles, out, friction);

TEST_CASE("roles come from the declaration: identity and prepared-state texts follow the table") {
    staged_case c;
    app::options opt("toy", "toy");
    app::add_parameters(opt, c, "{}");
    CHECK(opt.role_of("swimmer.mass") == app::key_role::run_result);
    CHECK(opt.role_of("stroke.cycles") == app::key_role::extent);
    CHECK(opt.role_of("out") == app::key_role::operational);
    CHECK(opt.role_of("contact.mu") == app::key_role::result);  // a nested row's members: their own (default) role
    CHECK(opt.canonical_text({app::key_role::result, app::key_role::run_result}) ==
          "contact.mu = 0.4\nparticles.density = 1050\nswimmer.mass = 0.001\n");
    CHECK(opt.canonical_text(app::key_role::result) == "contact.mu = 0.4\nparticles.density = 1050\n");
    CHECK(opt.canonical_text(app::key_role::extent) == "stroke.cycles = 3\n");
}
