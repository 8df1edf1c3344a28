#pragma once
// The scene the scene and wall-kernel tests run: a flapping two-winged body
// over a frictional bed in a box open at the top.
#include <tellin/body/compound.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>

namespace tellin::test {

using wing = body::part<body::plate, body::hinge_motion>;
using two_wings = body::compound_body<wing, wing>;
using winged_bed = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>, integrate::velocity_verlet,
                         field::gravity, boundary::box<>, two_wings>;

}  // namespace tellin::test
