// Checkpoints (bit-identical restart, refusal of bad files), snapshots with
// their XDMF sidecars, and time series across restarts.
#include <doctest/doctest.h>

#include <tellin/boundary/plane.hpp>
#include <tellin/core/random.hpp>
#include <tellin/io/boundary_mesh.hpp>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/digest.hpp>
#include <tellin/io/text_file.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/io/time_series.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>

#include <omp.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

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

/// Number of particles whose position, velocity, angular velocity or id
/// differ in any bit (not approximately: exactly).
std::size_t mismatches(const frictional_scene& a, const frictional_scene& b) {
    if (a.particles.local_count() != b.particles.local_count()) return std::size_t(-1);
    std::size_t bad = 0;
    for (std::size_t i = 0; i < a.particles.local_count(); ++i) {
        const bool same = a.particles.id[i] == b.particles.id[i] && a.particles.x[i] == b.particles.x[i] &&
                          a.particles.v[i] == b.particles.v[i] && a.particles.rot.w[i] == b.particles.rot.w[i];
        bad += !same;
    }
    return bad;
}

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const io_error& e) {
        return e.what();
    }
    return "(no io_error)";
}

}  // namespace

TEST_CASE("checkpoint: a restart reproduces the original run bit for bit") {
    temp_dir dir("restart");
    const std::string path = dir.file("state.h5");
    const std::uint64_t k = 200, m = 200;

    frictional_scene original = dropped_scene();
    original.run(k);
    REQUIRE(original.pair_contact_count() > 0);
    io::write_checkpoint(original, path, "drop-test");
    CHECK(fs::exists(path));
    CHECK_FALSE(fs::exists(path + ".tmp"));
    const std::size_t builds_before = original.neighbor_list().builds();
    original.run(m);
    // The continuation must exercise list rebuilds (history carried by id,
    // spatial re-sort) and friction, or the test proves little.
    CHECK(original.neighbor_list().builds() > builds_before);
    real spin = 0;
    for (const auto& w : original.particles.rot.w) spin = std::max(spin, w.norm());
    CHECK(spin > 0);

    SUBCASE("into a fresh scene configured the same way") {
        frictional_scene restarted = configured_scene();
        io::read_checkpoint(restarted, path, "drop-test");
        CHECK(restarted.step_count == k);
        CHECK(restarted.particles.local_count() == original.particles.local_count());
        restarted.run(m);
        CHECK(restarted.step_count == original.step_count);
        CHECK(restarted.time == original.time);
        CHECK(mismatches(original, restarted) == 0);
        CHECK(restarted.particles.next_id() == original.particles.next_id());
    }
    SUBCASE("into a scene that already holds and ran other particles") {
        frictional_scene restarted = dropped_scene();
        restarted.run(17);
        io::read_checkpoint(restarted, path);  // no tag expected: any tag accepted
        restarted.run(m);
        CHECK(mismatches(original, restarted) == 0);
    }
    SUBCASE("with another number of threads (restart on another machine)") {
        const int threads = omp_get_max_threads();
        omp_set_num_threads(threads == 1 ? 2 : 1);
        frictional_scene restarted = configured_scene();
        io::read_checkpoint(restarted, path, "drop-test");
        restarted.run(m);
        omp_set_num_threads(threads);
        CHECK(mismatches(original, restarted) == 0);
    }
    SUBCASE("a checkpoint of a restarted scene restarts identically too") {
        frictional_scene first = configured_scene();
        io::read_checkpoint(first, path, "drop-test");
        first.run(m / 2);
        io::write_checkpoint(first, path, "drop-test");  // replaces the old file
        frictional_scene second = configured_scene();
        io::read_checkpoint(second, path, "drop-test");
        second.run(m - m / 2);
        CHECK(mismatches(original, second) == 0);
    }
}

// A checkpoint taken before the first step (right after adding particles):
// the loaded scene initialises itself on its first step.
TEST_CASE("checkpoint: before the first step") {
    temp_dir dir("step0");
    const std::string path = dir.file("state.h5");
    frictional_scene original = dropped_scene();
    io::write_checkpoint(original, path);
    original.run(50);
    frictional_scene restarted = configured_scene();
    io::read_checkpoint(restarted, path);
    restarted.run(50);
    CHECK(mismatches(original, restarted) == 0);
}

TEST_CASE("checkpoint: bad files are refused with an io_error naming the path and the reason") {
    temp_dir dir("refuse");
    const std::string good = dir.file("good.h5");
    frictional_scene s = dropped_scene();
    s.run(30);
    io::write_checkpoint(s, good, "drop-test");

    SUBCASE("missing file") {
        const std::string p = dir.file("nope.h5");
        frictional_scene t = configured_scene();
        CHECK_THROWS_AS(io::read_checkpoint(t, p), io_error);
        const std::string msg = message_of([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("does not exist") != std::string::npos);
    }
    SUBCASE("garbage bytes") {
        const std::string p = dir.file("garbage.h5");
        std::ofstream(p, std::ios::binary) << "this is not an HDF5 file, just some bytes\n";
        frictional_scene t = configured_scene();
        const std::string msg = message_of([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("cannot be read") != std::string::npos);
        CHECK(t.particles.local_count() == 0);
    }
    SUBCASE("file cut in half (a crash while copying)") {
        const std::string p = dir.file("cut.h5");
        fs::copy_file(good, p);
        fs::resize_file(p, fs::file_size(p) / 2);
        frictional_scene t = configured_scene();
        const std::string msg = message_of([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("truncated") != std::string::npos);
        CHECK(t.particles.local_count() == 0);
    }
    SUBCASE("empty file") {
        const std::string p = dir.file("empty.h5");
        std::ofstream(p, std::ios::binary).close();
        frictional_scene t = configured_scene();
        CHECK(message_of([&] { io::read_checkpoint(t, p); }).find(p) != std::string::npos);
    }
    SUBCASE("no 'complete' marker (writer stopped before finishing)") {
        const std::string p = dir.file("incomplete.h5");
        {
            io::checkpoint_writer w(p, "drop-test");
            s.serialize(w);
            w.file().close();  // no finish(): no marker
        }
        frictional_scene t = configured_scene();
        const std::string msg = message_of([&] { io::read_checkpoint(t, p, "drop-test"); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("incomplete") != std::string::npos);
    }
    SUBCASE("another scene's checkpoint") {
        frictional_scene t = configured_scene();
        const std::string msg = message_of([&] { io::read_checkpoint(t, good, "couette"); });
        CHECK(msg.find(good) != std::string::npos);
        CHECK(msg.find("drop-test") != std::string::npos);
        CHECK(msg.find("couette") != std::string::npos);
        CHECK(t.particles.local_count() == 0);
    }
    SUBCASE("an HDF5 file that is not a checkpoint") {
        const std::string p = dir.file("other.h5");
        {
            auto f = io::hdf5_file::create(p);
            f.write_scalar("time", 1.0);
        }
        frictional_scene t = configured_scene();
        CHECK(message_of([&] { io::read_checkpoint(t, p); }).find("not a tellin checkpoint") != std::string::npos);
    }
    SUBCASE("a removed dataset: the checksum no longer matches") {
        const std::string p = dir.file("holed.h5");
        fs::copy_file(good, p);
        {
            auto f = io::hdf5_file::open(p, io::open_mode::read_write);
            REQUIRE(H5Ldelete(f.id(), "list/history", H5P_DEFAULT) >= 0);
        }
        frictional_scene t = configured_scene();
        const std::string msg = message_of([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("corrupt") != std::string::npos);
        CHECK(t.particles.local_count() == 0);
    }
    SUBCASE("a missing dataset is named (checksum made to match: a writer that left it out)") {
        const std::string p = dir.file("holed2.h5");
        fs::copy_file(good, p);
        {
            auto f = io::hdf5_file::open(p, io::open_mode::read_write);
            REQUIRE(H5Ldelete(f.id(), "list/history", H5P_DEFAULT) >= 0);
            f.write_attribute("/", "checksum", io::content_digest(f, {"checksum", "complete"}));
        }
        frictional_scene t = configured_scene();
        const std::string msg = message_of([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("list/history") != std::string::npos);
        CHECK(t.particles.local_count() == 0);  // all-or-nothing load
    }
    SUBCASE("one changed number in a dataset is detected") {
        const std::string p = dir.file("flipped.h5");
        fs::copy_file(good, p);
        {
            auto f = io::hdf5_file::open(p, io::open_mode::read_write);
            auto v = f.read<vec3>("particles/velocity");
            REQUIRE(v.size() > 3);
            v[3].x() = std::nextafter(v[3].x(), 1.0);  // one ulp
            f.write("particles/velocity", v);
        }
        frictional_scene t = configured_scene();
        const std::string msg = message_of([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find("corrupt") != std::string::npos);
        CHECK(t.particles.local_count() == 0);
    }
    SUBCASE("flipped bytes anywhere in the file are refused, never loaded") {
        // Raw bit flips at seeded offsets: HDF5's metadata checksums, the
        // content checksum or a read error catch every one.
        const auto size = fs::file_size(good);
        rng g(20261217);
        for (int trial = 0; trial < 24; ++trial) {
            const std::string p = dir.file("bits.h5");
            fs::remove(p);
            fs::copy_file(good, p);
            const auto at = std::uint64_t(g.uniform(0, double(size)));
            {
                std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
                f.seekg(std::streamoff(at));
                char c = 0;
                f.get(c);
                c = char(c ^ (1 << (trial % 8)));
                f.seekp(std::streamoff(at));
                f.put(c);
            }
            frictional_scene t = configured_scene();
            bool refused = false;
            try {
                io::read_checkpoint(t, p, "drop-test");
                // A flip in unused bytes (padding, free space) changes no
                // content: then the loaded state must be the original.
                CHECK(io::state_digest(t) == io::state_digest(s));
            } catch (const io_error&) {
                refused = true;
            }
            INFO("byte ", at, " of ", size, " refused: ", refused);
            CHECK((refused || io::state_digest(t) == io::state_digest(s)));
        }
    }
    SUBCASE("a scene with other walls: refused, the scene left as it was") {
        frictional_scene t = configured_scene(/*closed_top=*/true);
        const std::string msg = message_of([&] { io::read_checkpoint(t, good); });
        CHECK(msg.find(good) != std::string::npos);
        CHECK(msg.find("walls") != std::string::npos);
        CHECK(t.particles.local_count() == 0);
        CHECK(t.step_count == 0);
    }
    SUBCASE("a failed write leaves the previous checkpoint intact and no .tmp") {
        const auto size = fs::file_size(good);
        // The target's folder does not exist: creating the .tmp fails.
        const std::string bad = dir.file("no_such_dir/state.h5");
        CHECK_THROWS_AS(io::write_checkpoint(s, bad), io_error);
        CHECK_FALSE(fs::exists(bad + ".tmp"));
        frictional_scene t = configured_scene();
        io::read_checkpoint(t, good, "drop-test");
        CHECK(fs::file_size(good) == size);
        CHECK(t.step_count == s.step_count);
    }
}

TEST_CASE("hdf5_file: round trip of every element type, strict types on read") {
    temp_dir dir("h5");
    const std::string p = dir.file("a.h5");
    const std::vector<double> d{1.5, -2.25, 1e-300};
    const std::vector<std::int32_t> i32{1, -2, 2147483647};
    const std::vector<std::int64_t> i64{-9000000000LL};
    const std::vector<std::uint64_t> u64{18446744073709551615ULL, 0};
    const std::vector<std::int8_t> i8{-1, 0, 127};
    const std::vector<vec3> v3{vec3(1, 2, 3), vec3(-4, 5.5, 1e-9)};
    {
        auto f = io::hdf5_file::create(p);
        f.write("a/b/c/d", d);
        f.write("i32", i32);
        f.write("i64", i64);
        f.write("u64", u64);
        f.write("i8", i8);
        f.write("v3", v3);
        f.write("empty", std::vector<vec3>{});
        f.write_scalar("flag", true);
        f.write_attribute("a/b", "label", std::string("hello"));
        f.write_attribute("/", "n", std::uint64_t(7));
    }
    auto f = io::hdf5_file::open(p);
    CHECK(f.read<double>("a/b/c/d") == d);
    CHECK(f.read<std::int32_t>("i32") == i32);
    CHECK(f.read<std::int64_t>("i64") == i64);
    CHECK(f.read<std::uint64_t>("u64") == u64);
    CHECK(f.read<std::int8_t>("i8") == i8);
    CHECK(f.read<vec3>("v3") == v3);
    CHECK(f.read<vec3>("empty").empty());
    CHECK(f.dims("v3") == std::vector<hsize_t>{2, 3});
    CHECK(f.read_scalar<bool>("flag"));
    CHECK(f.read_attribute<std::string>("a/b", "label") == "hello");
    CHECK(f.read_attribute<std::uint64_t>("/", "n") == 7);
    CHECK(f.exists("a/b/c"));
    CHECK_FALSE(f.exists("a/x/c"));
    // No silent conversions: int32 is not read as uint64, 1-D not as N x 3.
    CHECK_THROWS_AS(f.read<std::uint64_t>("i32"), io_error);
    CHECK_THROWS_AS(f.read<vec3>("a/b/c/d"), io_error);
    const std::string msg = message_of([&] { (void)f.read<double>("nothing/here"); });
    CHECK(msg.find(p) != std::string::npos);
    CHECK(msg.find("nothing/here") != std::string::npos);
}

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

TEST_CASE("time_series: append, reopen to append, refuse other columns, truncate on resume") {
    temp_dir dir("series");
    const std::string p = dir.file("energy.h5");
    const std::vector<std::string> cols{"t", "E_kin", "E_el"};
    {
        io::time_series ts(p, cols, std::nullopt, /*buffer_rows=*/2);  // small buffer: exercise auto flush
        for (int k = 1; k <= 5; ++k) ts.append({0.1 * k, 10.0 * k, -1.0 * k});
        CHECK(ts.rows() == 5);
        CHECK_THROWS_AS(ts.append({1.0, 2.0}), input_error);
        CHECK(ts.column("E_kin") == std::vector<double>{10, 20, 30, 40, 50});
    }
    {
        io::time_series ts(p, cols);
        CHECK(ts.rows() == 5);
        for (int k = 6; k <= 8; ++k) ts.append({0.1 * k, 10.0 * k, -1.0 * k});
        ts.close();
    }
    {
        auto f = io::hdf5_file::open(p);
        CHECK(f.read<double>("E_el") == std::vector<double>{-1, -2, -3, -4, -5, -6, -7, -8});
        CHECK(f.read_string_list_attribute("/", "columns") == cols);
    }
    SUBCASE("other columns are refused and the file kept") {
        const std::string msg = message_of([&] { io::time_series ts(p, {"t", "E_kin"}); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("E_el") != std::string::npos);
        io::time_series ts(p, cols);
        CHECK(ts.rows() == 8);
    }
    SUBCASE("resume from a checkpoint at t = 0.3 drops the later rows") {
        {
            io::time_series ts(p, cols, 0.3 + 1e-12);
            CHECK(ts.rows() == 3);
            ts.append({0.4, 40.5, -4.5});
        }
        io::time_series ts(p, cols);
        CHECK(ts.column("t").size() == 4);
        CHECK(ts.column("E_kin") == std::vector<double>{10, 20, 30, 40.5});
        ts.truncate_after(0.0);
        CHECK(ts.rows() == 0);
    }
    SUBCASE("a flush cut short by a crash: columns are cut to whole rows") {
        {
            auto f = io::hdf5_file::open(p, io::open_mode::read_write);
            auto d = f.open_dataset("E_el");
            const hsize_t shorter = 6;
            REQUIRE(H5Dset_extent(d.get(), &shorter) >= 0);
        }
        io::time_series ts(p, cols);
        CHECK(ts.rows() == 6);
        CHECK(ts.column("t").size() == 6);
        CHECK(ts.column("E_kin").size() == 6);
    }
    SUBCASE("a file that is not a time series is not touched") {
        const std::string other = dir.file("other.h5");
        std::ofstream(other) << "notes";
        CHECK_THROWS_AS(io::time_series(other, cols), io_error);
        std::stringstream t;
        t << std::ifstream(other).rdbuf();
        CHECK(t.str() == "notes");
    }
}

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

TEST_CASE("write_text_atomic: whole file or the old one") {
    temp_dir dir("text");
    const std::string p = dir.file("summary.toml");
    io::write_text_atomic(p, "a = 1\n");
    CHECK(io::read_text_file(p) == "a = 1\n");
    io::write_text_atomic(p, "a = 2\ncomplete = true\n");
    CHECK(io::read_text_file(p) == "a = 2\ncomplete = true\n");
    CHECK_FALSE(fs::exists(p + ".tmp"));
    const std::string msg = message_of([&] { io::write_text_atomic(dir.file("missing/x.toml"), "x"); });
    CHECK(msg.find("missing/x.toml") != std::string::npos);
    CHECK(io::read_text_file(p) == "a = 2\ncomplete = true\n");
}

namespace {
/// Volume enclosed by a closed mesh (divergence theorem): positive when every
/// triangle is counter-clockwise seen from outside.
double enclosed_volume(const io::triangle_mesh& m) {
    double v = 0;
    for (std::size_t t = 0; t < m.triangles(); ++t) {
        const vec3& a = m.vertex[m.triangle[3 * t]];
        const vec3& b = m.vertex[m.triangle[3 * t + 1]];
        const vec3& c = m.vertex[m.triangle[3 * t + 2]];
        v += a.dot(b.cross(c)) / 6;
    }
    return v;
}
double polygon_area(const std::vector<vec3>& p) {
    vec3 a = vec3::Zero();
    for (std::size_t k = 1; k + 1 < p.size(); ++k) a += (p[k] - p[0]).cross(p[k + 1] - p[0]) / 2;
    return a.norm();
}
}  // namespace

TEST_CASE("boundary mesh: boxes and cylinders enclose their volume outward; planes cut the domain box exactly") {
    io::triangle_mesh box;
    const mat3 rot = Eigen::AngleAxis<double>(0.7, vec3(1, 2, 3).normalized()).toRotationMatrix();
    io::add_box(box, vec3(0.3, -0.2, 1.0), rot, vec3(0.5e-3, 7.5e-3, 7.5e-3), 4);
    CHECK(box.triangles() == 12);
    CHECK(enclosed_volume(box) == doctest::Approx(8 * 0.5e-3 * 7.5e-3 * 7.5e-3).epsilon(1e-9));
    for (auto id : box.boundary) CHECK(id == 4);
    io::triangle_mesh cyl;
    io::add_cylinder(cyl, vec3(1, 1, 1), rot, 1e-3, 5e-3, 0, 24);
    // a 24-gon prism: (N/2) r^2 sin(2 pi / N) x height
    CHECK(enclosed_volume(cyl) == doctest::Approx(12 * 1e-6 * std::sin(2 * std::numbers::pi / 24) * 10e-3).epsilon(1e-9));
    const vec3 lo(0, 0, 0), hi(1, 1, 1);
    const auto square = io::plane_in_box(vec3(0, 0, 0.25), vec3::UnitZ(), lo, hi);
    CHECK(square.size() == 4);
    CHECK(polygon_area(square) == doctest::Approx(1.0));
    const auto face = io::plane_in_box(lo, vec3::UnitX(), lo, hi);  // a wall on the box's own face
    CHECK(face.size() == 4);
    CHECK(polygon_area(face) == doctest::Approx(1.0));
    // x + y + z = 1.5 cuts the unit cube in a regular hexagon of side sqrt(2)/2
    const auto hexagon = io::plane_in_box(vec3(0.5, 0.5, 0.5), vec3(1, 1, 1).normalized(), lo, hi);
    CHECK(hexagon.size() == 6);
    CHECK(polygon_area(hexagon) == doctest::Approx(3 * std::sqrt(3.0) / 2 * 0.5));
    CHECK(io::plane_in_box(vec3(0, 0, 2), vec3::UnitZ(), lo, hi).empty());
}
