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

#include "drop_scene.hpp"
#include "io_support.hpp"

using namespace tellin;
using namespace tellin::test;
namespace fs = std::filesystem;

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
