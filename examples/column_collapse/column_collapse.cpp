// A granular column collapse: a scene of one's own, from nothing.
//
// A column of spheres, L0 long and about a L0 high, is held by a gate at
// x = L0 at one end of a channel of width W (a rough floor of glued grains,
// frictional side walls) and released by pulling the gate away faster than the grains can follow.
// The deposit's runout L_f is compared with the experiments' scaling for
// rectangular channels, (L_f - L0) / L0 = 1.2 a for a < 1.8 and 1.9 a^(2/3)
// above (Lube et al. 2005, Phys. Rev. E 72, 041301; Lajeunesse et al. 2005
// find the same law within their materials' spread).
//
// This file is the user's guide's worked example (docs/guide/README.md): a
// scene type, walls, insertion, settling, a moving wall, snapshots for
// ParaView, and options from the command line or a TOML file.
#include <tellin/app/main.hpp>
#include <tellin/app/options.hpp>
#include <tellin/app/parameters.hpp>
#include <tellin/core/error.hpp>
#include <tellin/io/snapshot.hpp>
#include <tellin/io/text_file.hpp>
#include <tellin/particles/insertion.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/plugins/mindlin_coulomb.hpp>
#include <tellin/scene/scene.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

namespace {

// The scene is a type: Hertz normal law, Mindlin-Coulomb friction on every
// contact, velocity Verlet, gravity, no rigid bodies.
using column_scene = tellin::scene<
    tellin::contact_model<tellin::plugins::hertz_viscoelastic, tellin::plugins::mindlin_coulomb>,
    tellin::integrate::velocity_verlet, tellin::field::gravity>;

struct settings {
    double aspect = 1.0;            // target a = H0 / L0 of the settled column
    double column_length = 10e-3;   // L0 (m)
    double channel_width = 6e-3;    // W (m)
    double diameter = 1e-3;         // mean sphere diameter (m), +/- 12 %
    tellin::plugins::mindlin_coulomb::parameters friction{};  // of particles and walls (contact.mu)
    double dt = 1e-5;               // s
    double gate_speed = 2.0;        // m/s, the gate's retreat
    double rest_energy = 1e-5;      // at rest when the mean kinetic energy < this x m g d
    double max_time = 2.0;          // s of collapse before giving up
    bool rough_floor = true;        // a layer of glued spheres on the floor
    std::int64_t seed = 1;
    std::string out;                // folder for snapshots and the deposit profile ("": none)
};

double sphere_volume(double d) { return std::numbers::pi / 6 * d * d * d; }

/// The deposit's front: the end of the contiguous run of 1 d bins along the
/// channel, from the back wall, that hold a free sphere (a grain bounced
/// ahead of the deposit does not count).
double deposit_front(const column_scene& s, double d) {
    std::vector<bool> occupied;
    for (std::size_t i = 0; i < s.particles.local_count(); ++i) {
        if (s.particles.fixed(i)) continue;
        const auto b = std::size_t(std::max(0.0, double(s.particles.x[i].x())) / d);
        if (b >= occupied.size()) occupied.resize(b + 1, false);
        occupied[b] = true;
    }
    std::size_t b = 0;
    while (b < occupied.size() && occupied[b]) ++b;
    return double(b) * d;
}

/// Mean kinetic energy per free sphere behind x_max over its mean m g d
/// (the 1/n of both means cancels): the "at rest" measure.
double rest_measure(const column_scene& s, double d, double x_max) {
    double e = 0, m = 0;
    for (std::size_t i = 0; i < s.particles.local_count(); ++i) {
        if (s.particles.fixed(i) || s.particles.x[i].x() > x_max) continue;
        e += 0.5 * s.particles.mass[i] * s.particles.v[i].squaredNorm();
        m += s.particles.mass[i];
    }
    return m > 0 ? e / (m * s.field.g.norm() * d) : 0;
}

/// Run until the spheres behind the deposit's front are at rest (checked
/// every 1 ms, after at least 20 ms) or `limit` seconds pass.
bool run_to_rest(column_scene& s, const settings& c, double limit, const char* what) {
    const auto chunk = std::uint64_t(std::llround(1e-3 / c.dt));
    const double t_start = double(s.time);
    double measure = 0;
    while (double(s.time) < t_start + limit) {
        s.run(chunk);
        measure = rest_measure(s, c.diameter, deposit_front(s, c.diameter));
        if (measure < c.rest_energy && double(s.time) > t_start + 0.02) return true;
    }
    std::fprintf(stderr, "column_collapse: %s not at rest after %.2f s (mean KE = %.3g m g d, threshold %.3g)\n", what,
                 limit, measure, c.rest_energy);
    return false;
}

/// The value below which a fraction q of v lies.
double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[std::size_t(q * double(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
    return tellin::app::guarded_main("column_collapse", [&] {
        settings c;
        tellin::app::options opt("column_collapse", "granular column collapse in a channel (docs/guide)");
        opt.add("aspect", c.aspect, "target aspect ratio a = H0 / L0 of the settled column", 0.1, 20);
        opt.add("column_length", c.column_length, "column length L0 (m)", 1e-3, 1);
        opt.add("channel_width", c.channel_width, "channel width W (m)", 1e-3, 1);
        opt.add("diameter", c.diameter, "mean sphere diameter d (m)", 1e-4, 1e-1);
        tellin::app::add_parameters(opt, c.friction, "contact.{}");  // particles and walls
        opt.alias("mu", "contact.mu");
        opt.add("dt", c.dt, "time step (s)", 1e-8, 1e-3);
        opt.add("gate_speed", c.gate_speed, "speed of the gate's retreat (m/s)", 0.1, 100);
        opt.add("rest_energy", c.rest_energy, "at rest below this mean kinetic energy / (m g d)", 1e-12, 1);
        opt.add("max_time", c.max_time, "longest collapse to wait for (s)", 0.01, 100);
        opt.add("rough_floor", c.rough_floor, "glue a layer of spheres on the floor (false: a flat frictional floor)");
        opt.add("seed", c.seed, "insertion seed", 0, 1e18);
        opt.add("out", c.out, "folder for snapshots (HDF5 + XDMF) and deposit.csv; empty: none");
        if (!opt.parse(argc, argv)) return 0;
        const double L0 = c.column_length, W = c.channel_width, d = c.diameter;
        if (L0 < 4 * d || W < 3 * d)
            tellin::fail("the column must be at least 4 d long and the channel 3 d wide "
                         "(got L0 = {} m, W = {} m, d = {} m)", L0, W, d);

        // The channel: long enough for the runout of the scaling law, twice over.
        const double H0 = c.aspect * L0;
        const double reach = L0 * (1 + 2 * (c.aspect < 1.8 ? 1.2 * c.aspect : 1.9 * std::cbrt(c.aspect * c.aspect)));
        const tellin::aabb channel{tellin::vec3::Zero(), tellin::vec3(reach + 2 * L0, W, 3.5 * H0 + 12 * d)};

        column_scene s;
        s.config.dt = c.dt;
        s.config.domain = {channel.lo - tellin::vec3::Constant(2 * d), channel.hi + tellin::vec3::Constant(2 * d)};
        s.friction_pp = s.friction_pw = tellin::plugins::mindlin_coulomb(c.friction);
        s.walls = tellin::boundary::box_container(channel);
        // The gate: a wall at x = L0 facing the column (normal -x).
        s.walls.emplace_back(tellin::vec3(L0, 0, 0), -tellin::vec3::UnitX(), "gate");
        const std::size_t gate = s.walls.size() - 1;

        // A rough floor: one layer of glued spheres of diameter d, touching
        // on a square lattice. On a flat floor, spheres with sliding friction
        // and no rolling resistance roll on with almost no loss and a layer
        // of them spreads over the whole channel; glued grains stop them, as
        // the sandpaper or glued beads of the experiments do.
        std::size_t floor_count = 0;
        if (c.rough_floor) {
            for (double x = d / 2; x < channel.hi.x() - d / 2; x += d)
                for (double y = d / 2; y < W - d / 2 + 1e-12; y += d) {
                    s.particles.fix(s.particles.add(tellin::vec3(x, y, d / 2), tellin::vec3::Zero(), d / 2, 1050));
                    ++floor_count;
                }
        }
        const double base = c.rough_floor ? d : 0;  // the floor's top

        // Random loose insertion in a region taller than the column; the
        // count fills L0 x W x H0 at a packing fraction of 0.6 once settled.
        tellin::polydisperse_spheres gen({.mean_diameter = d, .half_width = 0.12 * d, .seed = std::uint64_t(c.seed)});
        const auto n = std::size_t(std::llround(0.6 * L0 * W * H0 / sphere_volume(d)));
        const tellin::aabb fill{tellin::vec3(0, 0, base), tellin::vec3(L0, W, base + 3.5 * H0 + 6 * d)};
        const auto report = tellin::insert_random(s.particles, gen, fill, n);
        if (report.inserted < n)
            throw tellin::error(fmt::format("only {} of {} spheres fitted the fill region", report.inserted, n));
        s.config.characteristic_speed = std::max(c.gate_speed, std::sqrt(2 * s.field.g.norm() * fill.hi.z()));
        s.initialize();

        if (!run_to_rest(s, c, 1.0, "the column")) return 4;
        std::vector<double> top;
        for (std::size_t i = 0; i < s.particles.local_count(); ++i)
            if (!s.particles.fixed(i)) top.push_back(s.particles.x[i].z() + s.particles.radius[i] - base);
        const double H0_settled = quantile(top, 0.99);
        const double a = H0_settled / L0;
        const std::size_t count = s.particles.local_count();
        if (!c.out.empty()) {
            std::filesystem::create_directories(c.out);
            tellin::io::write_text_atomic(c.out + "/config.toml", opt.to_toml());  // the effective configuration
            s.config.record_pair_forces = true;
            s.step();
            tellin::io::write_snapshot(s, c.out + "/column.h5");
        }
        fmt::print("settled column: {} spheres (and {} glued in the floor), H0 = {:.2f} mm, a = {:.3f} (t = {:.3f} s)\n",
                   count - floor_count, floor_count, 1e3 * H0_settled, a, double(s.time));

        // Release: the gate retreats along +x, faster than any grain.
        const double t_release = s.time;
        s.walls[gate].velocity = tellin::vec3(c.gate_speed, 0, 0);
        const bool at_rest = run_to_rest(s, c, c.max_time, "the deposit");
        if (s.removed_outside != 0 || s.particles.local_count() != count)
            throw tellin::error(fmt::format("{} spheres left the channel", count - s.particles.local_count()));

        const double Lf = deposit_front(s, d);
        std::size_t ahead = 0;  // free spheres beyond the front
        for (std::size_t i = 0; i < count; ++i) ahead += !s.particles.fixed(i) && s.particles.x[i].x() > Lf;
        const double runout = (Lf - L0) / L0;
        const double scaling = a < 1.8 ? 1.2 * a : 1.9 * std::cbrt(a * a);
        if (!c.out.empty()) {
            s.config.record_pair_forces = true;
            s.step();
            tellin::io::write_snapshot(s, c.out + "/deposit.h5");
            // the deposit's height profile, 1 d bins along the channel
            double x_end = Lf;
            for (std::size_t i = 0; i < count; ++i) x_end = std::max(x_end, double(s.particles.x[i].x()));
            const auto bins = std::size_t(std::ceil(x_end / d)) + 1;
            std::vector<double> h(bins, 0);
            for (std::size_t i = 0; i < count; ++i) {
                if (s.particles.fixed(i)) continue;
                const auto b = std::min(bins - 1, std::size_t(std::max(0.0, s.particles.x[i].x()) / d));
                h[b] = std::max(h[b], s.particles.x[i].z() + s.particles.radius[i] - base);
            }
            std::FILE* f = std::fopen((c.out + "/deposit.csv").c_str(), "w");
            if (!f) throw tellin::io_error(fmt::format("cannot write '{}/deposit.csv'", c.out));
            std::fprintf(f, "x_m,height_m\n");
            for (std::size_t b = 0; b < bins; ++b) std::fprintf(f, "%.6g,%.6g\n", (double(b) + 0.5) * d, h[b]);
            std::fclose(f);
        }
        fmt::print("deposit after {:.3f} s: L_f = {:.2f} mm, runout (L_f - L0)/L0 = {:.3f}; scaling {} = {:.3f} "
                   "(ratio {:.2f}); {} spheres beyond the front; at rest: {}\n",
                   double(s.time) - t_release, 1e3 * Lf, runout, a < 1.8 ? "1.2 a" : "1.9 a^(2/3)", scaling,
                   runout / scaling, ahead, at_rest ? "yes" : "no");
        return at_rest ? 0 : 4;
    });
}
