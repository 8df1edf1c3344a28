// io/checkpoint.hpp: bit-identical restarts and refusal of bad files.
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
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <omp.h>
#include <unistd.h>

#include "drop_scene.hpp"
#include "io_support.hpp"

using namespace tellin;
using namespace tellin::test;
namespace fs = std::filesystem;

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
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("does not exist") != std::string::npos);
    }
    SUBCASE("garbage bytes") {
        const std::string p = dir.file("garbage.h5");
        std::ofstream(p, std::ios::binary) << "this is not an HDF5 file, just some bytes\n";
        frictional_scene t = configured_scene();
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("cannot be read") != std::string::npos);
        CHECK(t.particles.local_count() == 0);
    }
    SUBCASE("file cut in half (a crash while copying)") {
        const std::string p = dir.file("cut.h5");
        fs::copy_file(good, p);
        fs::resize_file(p, fs::file_size(p) / 2);
        frictional_scene t = configured_scene();
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, p); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("truncated") != std::string::npos);
        CHECK(t.particles.local_count() == 0);
    }
    SUBCASE("empty file") {
        const std::string p = dir.file("empty.h5");
        std::ofstream(p, std::ios::binary).close();
        frictional_scene t = configured_scene();
        CHECK(io_error_message([&] { io::read_checkpoint(t, p); }).find(p) != std::string::npos);
    }
    SUBCASE("no 'complete' marker (writer stopped before finishing)") {
        const std::string p = dir.file("incomplete.h5");
        {
            io::checkpoint_writer w(p, "drop-test");
            s.serialize(w);
            w.file().close();  // no finish(): no marker
        }
        frictional_scene t = configured_scene();
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, p, "drop-test"); });
        CHECK(msg.find(p) != std::string::npos);
        CHECK(msg.find("incomplete") != std::string::npos);
    }
    SUBCASE("another scene's checkpoint") {
        frictional_scene t = configured_scene();
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, good, "couette"); });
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
        CHECK(io_error_message([&] { io::read_checkpoint(t, p); }).find("not a tellin checkpoint") != std::string::npos);
    }
    SUBCASE("a removed dataset: the checksum no longer matches") {
        const std::string p = dir.file("holed.h5");
        fs::copy_file(good, p);
        {
            auto f = io::hdf5_file::open(p, io::open_mode::read_write);
            REQUIRE(H5Ldelete(f.id(), "list/history", H5P_DEFAULT) >= 0);
        }
        frictional_scene t = configured_scene();
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, p); });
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
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, p); });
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
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, p); });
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
        const std::string msg = io_error_message([&] { io::read_checkpoint(t, good); });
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
