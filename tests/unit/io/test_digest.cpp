// io/digest.hpp: content digests.
#include <doctest/doctest.h>
#include <tellin/boundary/plane.hpp>
#include <tellin/core/random.hpp>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/digest.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

using namespace tellin;
namespace fs = std::filesystem;

namespace {
using frictional_scene = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>>;

/// A fresh folder per test case, removed at the end.
struct temp_dir {
    fs::path path;
    explicit temp_dir(const std::string& name)
        : path(fs::temp_directory_path() / ("tellin_io_" + name + "_" + std::to_string(::getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~temp_dir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    [[nodiscard]] std::string file(const std::string& name) const { return (path / name).string(); }
};

/// Walls, domain, time step and law parameters: everything a restarted run
/// sets up again before reading the checkpoint.
frictional_scene configured_scene(bool closed_top = false) {
    frictional_scene s;
    s.law = plugins::hertz_viscoelastic({1.0e6, 0.34, 1.63e-5, true});
    s.friction_pp = plugins::mindlin_coulomb({0.4});
    s.friction_pw = plugins::mindlin_coulomb({0.3});
    s.config.dt = 1e-5;
    s.config.skin = 0.1e-3;
    s.config.characteristic_speed = 0.5;
    s.config.domain = {vec3(-1e-3, -1e-3, -1e-3), vec3(10.2e-3, 10.2e-3, 20e-3)};
    s.walls = boundary::box_container({vec3(0, 0, 0), vec3(9.2e-3, 9.2e-3, 15e-3)}, closed_top);
    return s;
}

/// 8 x 8 x 5 polydisperse spheres on a 1.15 mm lattice just above the floor,
/// thrown with random velocities: within a few tens of steps they collide
/// with each other and with the floor and side walls (normal, friction and
/// rolling all active, several list rebuilds with re-sorting).
frictional_scene dropped_scene() {
    frictional_scene s = configured_scene();
    rng random(42);
    const real h = 1.15e-3;
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 8; ++i) {
                const vec3 x(0.575e-3 + i * h, 0.575e-3 + j * h, 0.575e-3 + k * h);
                const vec3 v(random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3), random.uniform(-0.4, 0.1));
                s.particles.add(x, v, random.uniform(0.44e-3, 0.56e-3), 1050.0);
            }
    return s;
}
}  // namespace

TEST_CASE("digest: content digests are stable and see every change") {
    CHECK(io::digest_of_text("contact.mu = 0.4\n") == io::digest_of_text("contact.mu = 0.4\n"));
    CHECK(io::digest_of_text("contact.mu = 0.4\n") != io::digest_of_text("contact.mu = 0.40000000000000002\n"));
    // XXH3-64 of the empty input plus terminator is a fixed value: a change
    // of library or seed would change every stored checksum.
    CHECK(io::digest().hex() == "xxh3-64:2d06800538d394c2");  // XXH3_64bits("") from the xxHash spec
    temp_dir dir("digest");
    frictional_scene s = dropped_scene();
    s.run(20);
    const std::string a = dir.file("a.h5"), b = dir.file("b.h5");
    io::write_checkpoint(s, a, "t");
    io::write_checkpoint(s, b, "t");
    auto fa = io::hdf5_file::open(a), fb = io::hdf5_file::open(b);
    CHECK(fa.read_attribute<std::string>("/", "checksum") == fb.read_attribute<std::string>("/", "checksum"));
    frictional_scene t = configured_scene();
    io::read_checkpoint(t, a, "t");
    CHECK(io::state_digest(t) == io::state_digest(s));
    t.run(1);
    CHECK(io::state_digest(t) != io::state_digest(s));
}
