// The grid of domains' layout (scene/domain_grid.hpp) against layouts whose
// cut areas were worked out by hand, and its refusals.
#include <tellin/scene/domain_grid.hpp>

#include <doctest/doctest.h>

#include <string>

using namespace tellin;

namespace {
std::string refusal(auto&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("parse_grid_shape reads auto and AxBxC, and names what it cannot read") {
    CHECK(parse_grid_shape("auto") == grid_shape{0, 0, 0});
    CHECK(parse_grid_shape("2x2x1") == grid_shape{2, 2, 1});
    CHECK(parse_grid_shape("0x0x1") == grid_shape{0, 0, 1});
    for (const char* bad : {"2x2", "4", "axbxc", "2x2x1x", "-1x1x1", "2x2x1 ", ""})
        CHECK_MESSAGE(
            refusal([&] { (void)parse_grid_shape(bad); }).find(std::string("'") + bad + "'") != std::string::npos, bad);
}

TEST_CASE("choose_grid: the least cut area of the domains at least one ghost layer wide") {
    const real halo = 1.22e-3;  // 2 r_max + skin of the LAMMPS comparison bed
    // the paper's container, 80 x 65 mm, H0 = 32.5 mm. Cut areas (mm^2),
    // sum of (n_a - 1) times the section across a (2112.5, 2600, 5200):
    // 4 processes: 2x2x1 4712.5, 4x1x1 6337.5, 1x4x1 7800, 2x1x2 7312.5
    const vec3 paper(80e-3, 65e-3, 32.5e-3);
    CHECK(choose_grid(1, paper, halo) == grid_shape{1, 1, 1});
    CHECK(choose_grid(2, paper, halo) == grid_shape{2, 1, 1});  // slabs across the longest extent
    CHECK(choose_grid(3, paper, halo) == grid_shape{3, 1, 1});
    CHECK(choose_grid(4, paper, halo) == grid_shape{2, 2, 1});
    // 64: 8x4x2 27787.5 against 4x4x4 29737.5, 4x8x2 29737.5, 8x8x1 32987.5, 16x4x1 39487.5
    CHECK(choose_grid(64, paper, halo) == grid_shape{8, 4, 2});
    // a flat bed, 5 mm deep: columns, never layers (2x2x1 725 against 4x1x1 975)
    CHECK(choose_grid(4, vec3(80e-3, 65e-3, 5e-3), halo) == grid_shape{2, 2, 1});
    // a cube: the tie goes to the earlier axis
    CHECK(choose_grid(2, vec3(10e-3, 10e-3, 10e-3), halo) == grid_shape{2, 1, 1});
    // asked counts are kept, the zeros chosen
    CHECK(choose_grid(4, paper, halo, {4, 1, 1}) == grid_shape{4, 1, 1});
    CHECK(choose_grid(4, paper, halo, {0, 0, 4}) == grid_shape{1, 1, 4});
    CHECK(choose_grid(8, paper, halo, {0, 1, 0}) ==
          grid_shape{4, 1, 2});  // 4x1x2 11537.5, 8x1x1 14787.5, 2x1x4 17712.5
}

TEST_CASE("choose_grid refuses a count that does not divide as asked, and more domains than the box holds") {
    const vec3 paper(80e-3, 65e-3, 32.5e-3), cube(13.8e-3, 13.8e-3, 13.8e-3);
    const real halo = 1.22e-3;
    CHECK(refusal([&] {
              (void)choose_grid(3, paper, halo, {4, 1, 1});
          }).find("holds 4 domains, but 3 processes") != std::string::npos);
    CHECK(refusal([&] {
              (void)choose_grid(4, paper, halo, {3, 0, 0});
          }).find("4 processes do not divide as asked (3x?x?)") != std::string::npos);
    // 13.8 mm / 1.22 mm: 11 domains along each axis; 12 slabs, or 13 (prime) domains, do not fit
    const std::string slabs = refusal([&] { (void)choose_grid(12, cube, halo, {12, 1, 1}); });
    CHECK(slabs.find("ghost layer of 0.00122 m") != std::string::npos);
    CHECK(slabs.find("at most 11 x 11 x 11") != std::string::npos);
    CHECK(refusal([&] { (void)choose_grid(13, cube, halo); }).find("no grid of 13 domains") != std::string::npos);
    CHECK(choose_grid(12, cube, halo) == grid_shape{3, 2, 2});  // fits as a grid
}
