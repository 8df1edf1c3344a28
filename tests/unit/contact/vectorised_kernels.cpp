// Compiled with GCC's vectorisation report (tests/CMakeLists.txt): the
// contact kernels as the scenes instantiate them. check_vectorised.cmake
// then requires "loop vectorized" for each, since a kernel that stays scalar
// gives the same results 2 times slower (docs/performance/README.md) and
// no other test would notice.
#include <tellin/boundary/wall_kernel.hpp>
#include <tellin/contact/pair_kernel.hpp>
#include <tellin/friction/frictionless.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>

// external linkage: an instantiation over a type of an unnamed namespace is
// internal, unused, and dropped before it is ever optimised
namespace tellin_vectorisation_check {
struct no_energy {
    [[nodiscard]] tellin::vec3 velocity(std::size_t) const { return tellin::vec3::Zero(); }
    [[nodiscard]] tellin::vec3 spin(std::size_t) const { return tellin::vec3::Zero(); }
};
}  // namespace tellin_vectorisation_check

namespace tellin {
using tellin_vectorisation_check::no_energy;
using hertz = plugins::hertz_viscoelastic;
using mindlin = plugins::mindlin_coulomb;
// frictional pairs (the base swimmer, the bench at mu = 0.4)
template void pair_block_kernel<false, true, hertz, mindlin, 3, 64, vec3, no_energy>(
    const hertz&, const mindlin&, const index_t*, const index_t*, const staged_block<3, 64>&, const staged_block<3, 64>&,
    std::size_t, pair_block_outputs<true, 64, vec3>, real, const no_energy&);
// frictionless pairs (the frictionless variants)
template void pair_block_kernel<false, false, hertz, friction::frictionless, 2, 64, empty, no_energy>(
    const hertz&, const friction::frictionless&, const index_t*, const index_t*, const staged_block<2, 64>&,
    const staged_block<2, 64>&, std::size_t, pair_block_outputs<false, 64, empty>, real, const no_energy&);
// frictional walls
template void wall_block_kernel<hertz, mindlin, 3, 32>(const hertz&, const mindlin&, const boundary::plane&, std::size_t,
                                                       wall_lanes<3, 32>&, real);
}  // namespace tellin
