// A user project with output: a sphere on a wall, written as a snapshot and
// read back (tellin::io: HDF5).
#include <tellin/analysis/particle_frame_io.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    const std::string path = argc > 1 ? argv[1] : "consumer_io.h5";
    tellin::scene<tellin::contact_model<tellin::plugins::hertz_viscoelastic>> s;
    s.config.domain = {tellin::vec3(-0.01, -0.01, 0), tellin::vec3(0.01, 0.01, 0.02)};
    s.walls = tellin::boundary::box_container(s.config.domain);
    s.particles.add(tellin::vec3(0, 0, 0.6e-3), tellin::vec3::Zero(), 0.5e-3, 1050);
    s.config.record_pair_forces = true;  // the snapshot holds the contact network
    s.run(10);
    tellin::io::write_snapshot(s, path);
    const auto frame = tellin::analysis::read_particle_frame(path);
    std::printf("steps=%llu particles=%zu\n", static_cast<unsigned long long>(frame.step), frame.size());
}
