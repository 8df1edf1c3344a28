// io/parameters_io.hpp: every snapshot and checkpoint says which law and
// which values made it, under the executables' spellings, with units.
#include <doctest/doctest.h>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/snapshot.hpp>

#include <boost/hana/adapt_struct.hpp>

#include <array>
#include <cstdint>
#include <string>

#include "drop_scene.hpp"
#include "io_support.hpp"

using namespace tellin;

namespace {
/// A scenario's own configuration: a number, a switch, text and a nested law.
struct case_config {
    double mass = 6e-4;
    bool fresh = false;
    std::string preset = "small";
    plugins::mindlin_coulomb::parameters wall_friction{.friction_coefficient = 0.25};
    static constexpr std::array info{
        parameter_info{"mass", "swimmer mass m_s", "kg", positive, "swimmer.mass"},
        parameter_info{"fresh", "start over", "", {}, "run.fresh"},
        parameter_info{"preset", "preset name", "", {}, "preset"},
        parameter_info{"wall_friction", "walls", "", {}, "contact.wall_{}"},
    };
};
}  // namespace
BOOST_HANA_ADAPT_STRUCT(case_config, mass, fresh, preset, wall_friction);

namespace {
void check_parameters_of(const std::string& path) {
    auto f = io::hdf5_file::open(path, io::open_mode::read);
    CHECK(f.read_attribute<std::string>("parameters", "law") == "hertz_viscoelastic");
    CHECK(f.read_attribute<std::string>("parameters", "particle_wall") == "mindlin_coulomb");
    CHECK(f.read_scalar<double>("parameters/contact.youngs_modulus") == 1.0e6);
    CHECK(f.read_attribute<std::string>("parameters/contact.youngs_modulus", "units") == "Pa");
    CHECK(f.read_scalar<double>("parameters/contact.poisson_ratio") == 0.34);
    CHECK(f.read_attribute<std::string>("parameters/contact.poisson_ratio", "units") == "1");
    CHECK(f.read_scalar<double>("parameters/contact.dissipation") == 1.63e-5);
    CHECK(f.read_scalar<std::uint8_t>("parameters/contact.clamp_attractive") == 1);
    CHECK(f.read_scalar<double>("parameters/contact.mu") == 0.4);
    CHECK(f.read_scalar<double>("parameters/contact.wall_mu") == 0.3);  // the walls' own
    CHECK(f.read_attribute<std::string>("parameters/contact.wall_mu", "help").find("Coulomb") == 0);
    CHECK_FALSE(f.exists("parameters/contact.body_mu"));  // no bodies in this scene
    CHECK(f.read_scalar<double>("parameters/scene.dt") == 1e-5);
    CHECK(f.read_attribute<std::string>("parameters/scene.skin", "units") == "m");
}
}  // namespace

TEST_CASE("snapshots and checkpoints record the scene's law and friction parameters") {
    test::temp_dir dir("parameters");
    auto s = test::dropped_scene();
    s.config.record_pair_forces = true;  // a snapshot holds the contact network
    s.run(20);
    io::write_snapshot(s, dir.file("snap.h5"));
    check_parameters_of(dir.file("snap.h5"));
    io::write_checkpoint(s, dir.file("state.h5"), "drop-test");
    check_parameters_of(dir.file("state.h5"));
    // the checkpoint with them still reads back into a configured scene
    auto t = test::configured_scene();
    CHECK_NOTHROW(io::read_checkpoint(t, dir.file("state.h5"), "drop-test"));
    CHECK(t.particles.size() == s.particles.size());
}

TEST_CASE("a scenario's declared configuration in a snapshot: numbers, switches and nested laws as datasets, text as "
          "attributes, the scene's own values last") {
    test::temp_dir dir("case_parameters");
    auto s = test::dropped_scene();
    s.config.record_pair_forces = true;
    s.run(5);
    const case_config c;
    io::write_snapshot(s, dir.file("snap.h5"), [&](io::hdf5_file& f) { io::write_parameters(f, c, "{}"); });
    auto f = io::hdf5_file::open(dir.file("snap.h5"), io::open_mode::read);
    CHECK(f.read_scalar<double>("parameters/swimmer.mass") == 6e-4);
    CHECK(f.read_attribute<std::string>("parameters/swimmer.mass", "units") == "kg");
    CHECK(f.read_attribute<std::string>("parameters/swimmer.mass", "help") == "swimmer mass m_s");
    CHECK(f.read_scalar<std::uint8_t>("parameters/run.fresh") == 0);
    CHECK(f.read_attribute<std::string>("parameters", "preset") == "small");
    // the scene's wall friction (0.3) replaces the configuration's (0.25): a file says what ran
    CHECK(f.read_scalar<double>("parameters/contact.wall_mu") == 0.3);
    check_parameters_of(dir.file("snap.h5"));
}

TEST_CASE("parameters_part: a declared configuration in a checkpoint, which reads back with or without it") {
    test::temp_dir dir("case_checkpoint");
    auto s = test::dropped_scene();
    s.run(5);
    const case_config c;
    const io::parameters_part described{c};
    io::write_checkpoint(s, dir.file("state.h5"), "drop-test", described);
    {
        auto f = io::hdf5_file::open(dir.file("state.h5"), io::open_mode::read);
        CHECK(f.read_scalar<double>("parameters/swimmer.mass") == 6e-4);
        CHECK(f.read_attribute<std::string>("parameters", "preset") == "small");
    }
    auto t = test::configured_scene();
    CHECK_NOTHROW(io::read_checkpoint(t, dir.file("state.h5"), "drop-test", described));
    CHECK(io::state_digest(t) == io::state_digest(s));
}
