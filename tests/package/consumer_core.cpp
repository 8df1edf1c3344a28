// A user project: one frictional Hertz sphere resting on a wall.
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>

#include <cstdio>

int main() {
    tellin::scene<tellin::contact_model<tellin::plugins::hertz_viscoelastic, tellin::plugins::mindlin_coulomb>> s;
    s.config.domain = {tellin::vec3(-0.01, -0.01, 0), tellin::vec3(0.01, 0.01, 0.02)};
    s.walls = tellin::boundary::box_container(s.config.domain);
    s.particles.add(tellin::vec3(0, 0, 0.6e-3), tellin::vec3::Zero(), 0.5e-3, 1050);
    s.run(10);
    std::printf("steps=%llu\n", static_cast<unsigned long long>(s.step_count));
}
