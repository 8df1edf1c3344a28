// io/snapshot.hpp: particles and contacts in HDF5 with an XDMF sidecar.
#include <doctest/doctest.h>
#include <tellin/boundary/plane.hpp>
#include <tellin/core/random.hpp>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "drop_scene.hpp"
#include "io_support.hpp"

using namespace tellin;
using namespace tellin::test;
namespace fs = std::filesystem;

TEST_CASE("snapshot: HDF5 file with particles and contacts, XDMF sidecar by relative name") {
    temp_dir dir("snap");
    frictional_scene s = dropped_scene();
    s.run(119);
    // pair forces are kept only when asked: without them, a clear error and no file
    const std::string h5 = dir.file("snap_000120.h5");
    CHECK_FALSE(s.pair_forces_recorded());
    std::string why;
    try {
        io::write_snapshot(s, h5);
    } catch (const tellin::error& e) {
        why = e.what();
    }
    CHECK(why.find("record_pair_forces") != std::string::npos);
    CHECK_FALSE(fs::exists(h5));
    s.config.record_pair_forces = true;
    s.run(1);
    CHECK(s.pair_forces_recorded());
    io::write_snapshot(s, h5);
    CHECK_FALSE(fs::exists(h5 + ".tmp"));
    const std::string xdmf = dir.file("snap_000120.xdmf");
    REQUIRE(fs::exists(xdmf));

    const std::size_t n = s.particles.local_count();
    std::size_t pairs = 0, boundary = 0;
    s.for_each_pair_contact([&](auto...) { ++pairs; });
    s.for_each_boundary_contact([&](auto...) { ++boundary; });
    REQUIRE(pairs > 0);
    REQUIRE(boundary > 0);
    {
        auto f = io::hdf5_file::open(h5);
        CHECK(f.dims("particles/position") == std::vector<hsize_t>{n, 3});
        CHECK(f.read<vec3>("particles/position") == s.particles.x);
        CHECK(f.read<vec3>("particles/angular_velocity") == s.particles.rot.w);
        CHECK(f.read<std::uint64_t>("particles/id") == s.particles.id);
        CHECK(f.read<double>("particles/radius").size() == n);
        CHECK(f.read_scalar<double>("time") == s.time);
        CHECK(f.read_scalar<std::uint64_t>("step") == 120);
        const auto id1 = f.read<std::uint64_t>("contacts/pair/id1");
        CHECK(id1.size() == pairs);
        CHECK(f.dims("contacts/pair/normal_force") == std::vector<hsize_t>{pairs, 3});
        CHECK(f.dims("contacts/pair/tangential_force") == std::vector<hsize_t>{pairs, 3});
        for (auto id : id1) CHECK(id < s.particles.next_id());
        CHECK(f.read<std::int32_t>("contacts/boundary/boundary").size() == boundary);
        CHECK(f.dims("contacts/boundary/force") == std::vector<hsize_t>{boundary, 3});
        // every dataset names its unit (docs/guide/output.md)
        const std::vector<std::pair<const char*, const char*>> units{
            {"time", "s"}, {"particles/position", "m"}, {"particles/velocity", "m/s"},
            {"particles/angular_velocity", "rad/s"}, {"particles/radius", "m"}, {"particles/id", "1"},
            {"contacts/pair/point", "m"}, {"contacts/pair/normal_force", "N"}, {"contacts/pair/tangential_force", "N"},
            {"contacts/boundary/force", "N"}, {"boundaries/vertex", "m"}};
        for (const auto& [path, unit] : units) {
            CAPTURE(path);
            CHECK(f.read_attribute<std::string>(path, "units") == unit);
        }
    }
    const auto layout = io::read_snapshot_layout(h5);
    CHECK(layout.particles == n);
    CHECK(layout.pair_contacts == pairs);
    CHECK(layout.angular_velocity);

    std::stringstream text;
    text << std::ifstream(xdmf).rdbuf();
    const std::string x = text.str();
    CHECK(x.find("snap_000120.h5:/particles/position") != std::string::npos);
    CHECK(x.find(dir.path.string()) == std::string::npos);  // relative, survives a move
    CHECK(x.find("Polyvertex") != std::string::npos);
    CHECK(x.find("Name=\"velocity\"") != std::string::npos);
    CHECK(x.find("Name=\"radius\"") != std::string::npos);
    CHECK(x.find("Name=\"normal_force\"") != std::string::npos);
    CHECK(x.find("Name=\"tangential_force\"") != std::string::npos);
    CHECK(x.find(fmt::format("NumberOfElements=\"{}\"", n)) != std::string::npos);
    // the walls as a triangle mesh beside the particles, indexed as the boundary contacts
    {
        auto f = io::hdf5_file::open(h5);
        const auto tri = f.read<std::int32_t>("boundaries/boundary");
        CHECK(tri.size() == 2 * s.walls.size());  // each wall clipped to the domain: one quad
        CHECK(*std::max_element(tri.begin(), tri.end()) == std::int32_t(s.walls.size() - 1));
        CHECK(f.read_attribute<std::string>("boundaries", "names").find(s.walls[0].name) == 0);
        CHECK(layout.boundary_triangles == tri.size());
    }
    CHECK(x.find("TopologyType=\"Triangle\"") != std::string::npos);
    CHECK(x.find("snap_000120.h5:/boundaries/vertex") != std::string::npos);

    SUBCASE("series over several snapshots, files in a sub-folder") {
        fs::create_directories(dir.path / "frames");
        std::vector<std::string> files;
        std::vector<double> times;
        for (int k = 0; k < 3; ++k) {
            s.run(10);
            files.push_back((dir.path / "frames" / fmt::format("f{}.h5", k)).string());
            times.push_back(s.time);
            io::write_snapshot(s, files.back());
        }
        const std::string series = dir.file("series.xdmf");
        io::write_xdmf_series(files, times, series);
        std::stringstream t;
        t << std::ifstream(series).rdbuf();
        const std::string xs = t.str();
        CHECK(xs.find("CollectionType=\"Temporal\"") != std::string::npos);
        for (int k = 0; k < 3; ++k) CHECK(xs.find(fmt::format("frames/f{}.h5:/particles/position", k)) != std::string::npos);
        CHECK(xs.find(fmt::format("<Time Value=\"{}\"/>", times[2])) != std::string::npos);
        CHECK_THROWS_AS(io::write_xdmf_series(files, {0.0}, series), input_error);
        // Without times, the files' own times are used.
        const std::string own = dir.file("own_times.xdmf");
        io::write_xdmf_series(files, {}, own);
        std::stringstream o;
        o << std::ifstream(own).rdbuf();
        CHECK(o.str().find(fmt::format("<Time Value=\"{}\"/>", times[1])) != std::string::npos);
    }
}
