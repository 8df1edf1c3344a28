// scene/id_order_pass.hpp: in id order (settings::sum_order::ids) a run's bits
// depend on the particles alone, not on the store's order, the thread count,
// the skin (the list and when it is rebuilt) or a checkpoint in between;
// what a run split across processes needs.
#include <doctest/doctest.h>
#include <tellin/io/checkpoint.hpp>
#include <tellin/particles/insertion.hpp>
#include <tellin/scene/scene.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <random>
#include <vector>

#include <omp.h>

#include "scene_runs.hpp"
#include "support.hpp"
#include "winged_bed.hpp"

using namespace tellin;

namespace {
using winged = test::winged_bed;
using bed_only = scene<contact_model<plugins::hertz_viscoelastic, plugins::mindlin_coulomb>>;

struct variant {
    sum_order order = sum_order::ids;
    int threads = 1;
    bool sort = true;      // Morton sort at each rebuild
    real skin = 0.1e-3;    // m
    bool shuffle = false;  // the store permuted before the first step
    std::uint64_t checkpoint_at = 0;  // steps: save, load into a new scene, go on
    bool by_id = false;               // ... as the state keyed by ids (scene/id_keyed_state.hpp), then resume()
    bool energy = false;              // config.track_energy
};

template <class Scene>
void set_up(Scene& s, const variant& v) {
    s.config.parallel.min_items = 0;
    s.config.pair_sum_order = v.order;
    s.config.sort_on_rebuild = v.sort;
    s.config.skin = v.skin;
    s.config.track_energy = v.energy;
    test::small_bed(s, 400, 5);
    if (v.shuffle) {
        std::vector<std::size_t> perm(s.particles.local_count());
        std::iota(perm.begin(), perm.end(), std::size_t(0));
        std::shuffle(perm.begin(), perm.end(), std::mt19937_64(11));
        s.particles.permute(perm);
    }
    if constexpr (Scene::body_count > 0) {
        auto& b = std::get<0>(s.bodies);
        b.origin0 = vec3(3e-3, 2e-3, 4e-3);
        b.mass = 1e-4;
        b.free = true;  // its force moves it: the face sums are in the state
        auto& w = std::get<0>(b.parts);
        w.shape = body::plate(vec3(0.5e-3, 1.5e-3, 1.5e-3));
        w.motion.offset = vec3(0, 1.5e-3, 0);
        w.motion.angle = [](real t) { return 20.0 * t; };
        w.motion.rate = [](real) { return 20.0; };
        std::get<1>(b.parts) = w;
        std::get<1>(b.parts).motion.offset = vec3(0, -1.5e-3, 0);
    }
}

std::size_t last_contacts = 0;  // touching pairs at the end of the last run
std::vector<real> last_energy;   // the energy budget's terms and energies at the end of the last run (energy)

template <class Scene>
void note_end(const Scene& s) {
    last_contacts = s.pair_contact_count();
    last_energy = {s.energy.dissipated_normal, s.energy.dissipated_tangential, s.energy.tangential_stored,
                   s.energy.prescribed_work,   s.kinetic_energy(),             s.elastic_energy(),
                   s.potential_energy(),       s.energy_balance()};
}

/// The state by id after `steps`.
template <class Scene>
std::vector<vec3> run(const variant& v, std::uint64_t steps) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(v.threads);
    Scene s;
    set_up(s, v);
    std::vector<vec3> out;
    if (v.checkpoint_at > 0) {
        s.run(v.checkpoint_at);
        const auto path = (std::filesystem::temp_directory_path() / "tellin_test_sum_order.h5").string();
        Scene r;
        set_up(r, v);
        if (v.by_id) {
            io::write_checkpoint_by_id(s, path);
            io::checkpoint_reader rd(path);
            CHECK(io::holds_state_by_id(rd));
            io::read_checkpoint_by_id(r, rd);
            r.resume();
            CHECK(io::state_digest_by_id(r) == io::state_digest_by_id(s));
        } else {
            io::write_checkpoint(s, path);
            io::read_checkpoint(r, path);
        }
        std::filesystem::remove(path);
        r.run(steps - v.checkpoint_at);
        out = test::state_by_id(r);
        note_end(r);
    } else {
        s.run(steps);
        out = test::state_by_id(s);
        note_end(s);
    }
    omp_set_num_threads(before);
    return out;
}

bool same_bits(const std::vector<vec3>& a, const std::vector<vec3>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(a[i].data(), b[i].data(), sizeof(vec3)) != 0) return false;
    return true;
}

bool same_bits(const std::vector<real>& a, const std::vector<real>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(real)) == 0;
}

real largest_position_difference(const std::vector<vec3>& a, const std::vector<vec3>& b, std::size_t n) {
    real d = 0;
    for (std::size_t i = 0; i < n; ++i) d = std::max(d, (a[i] - b[i]).norm());
    return d;
}
}  // namespace

TEST_CASE_TEMPLATE("in id order the bits do not depend on the store's order, threads, skin or a checkpoint", Scene,
                   winged, bed_only) {
    constexpr std::uint64_t steps = 6000;  // the bed has landed: 3 contacts a particle
    const auto ref = run<Scene>({}, steps);
    CHECK(last_contacts > 400);
    CHECK(same_bits(ref, run<Scene>({.threads = 2}, steps)));
    CHECK(same_bits(ref, run<Scene>({.sort = false}, steps)));
    CHECK(same_bits(ref, run<Scene>({.shuffle = true}, steps)));
    CHECK(same_bits(ref, run<Scene>({.skin = real(0.25e-3)}, steps)));  // another list, other rebuild steps
    CHECK(same_bits(ref, run<Scene>({.threads = 2, .sort = false, .skin = real(0.05e-3), .shuffle = true}, steps)));
    CHECK(same_bits(ref, run<Scene>({.checkpoint_at = 2500}, steps)));
    CHECK(same_bits(ref, run<Scene>({.sort = false, .shuffle = true, .checkpoint_at = 2500}, steps)));
    // the state by id: no lists, the histories by id, the store in id order
    CHECK(same_bits(ref, run<Scene>({.checkpoint_at = 2500, .by_id = true}, steps)));
    CHECK(same_bits(ref, run<Scene>({.threads = 2, .shuffle = true, .checkpoint_at = 3001, .by_id = true}, steps)));
}

TEST_CASE_TEMPLATE("in id order the energy budget's bits do not depend on the store's order, threads, skin or a "
                   "checkpoint either",
                   Scene, winged, bed_only) {
    // its sums are exact (core/exact_sum.hpp): a split scene's processes add them in parts
    constexpr std::uint64_t steps = 6000;
    const auto plain = run<Scene>({}, steps);
    const auto ref = run<Scene>({.energy = true}, steps);
    CHECK(same_bits(ref, plain));  // keeping the budget changes no bit of the state
    const auto budget = last_energy;
    CHECK(budget[0] > 0);  // dissipated normal
    for (const variant& v : {variant{.threads = 2, .energy = true}, variant{.shuffle = true, .energy = true},
                             variant{.skin = real(0.25e-3), .energy = true},
                             variant{.threads = 2, .shuffle = true, .checkpoint_at = 3001, .by_id = true, .energy = true}}) {
        CHECK(same_bits(ref, run<Scene>(v, steps)));
        CHECK(same_bits(budget, last_energy));
    }
}

TEST_CASE("an id-keyed checkpoint is refused by the list reader, and the reverse, with a message") {
    const auto path = (std::filesystem::temp_directory_path() / "tellin_test_by_id_layout.h5").string();
    winged s;
    set_up(s, {});
    s.run(50);
    io::write_checkpoint_by_id(s, path);
    winged r;
    set_up(r, {});
    CHECK_THROWS_WITH_AS(io::read_checkpoint(r, path), doctest::Contains("read_checkpoint_by_id"), io_error);
    io::write_checkpoint(s, path);
    io::checkpoint_reader rd(path);
    CHECK_FALSE(io::holds_state_by_id(rd));
    CHECK_THROWS_WITH_AS(io::read_checkpoint_by_id(r, rd), doctest::Contains("by_id"), io_error);
    CHECK_THROWS_WITH_AS(r.resume(), doctest::Contains("restore_by_id"), error);
    std::filesystem::remove(path);
}

TEST_CASE_TEMPLATE("the tiled order depends on the store's order; the two orders differ by rounding", Scene, winged,
                   bed_only) {
    // without the Morton sort, which would put a shuffled store back in order
    const variant tiles{.order = sum_order::tiles, .sort = false};
    const variant tiles_shuffled{.order = sum_order::tiles, .sort = false, .shuffle = true};
    const variant ids{.sort = false};
    constexpr std::uint64_t steps = 6000;
    const auto a = run<Scene>(tiles, steps);
    // why the id order exists: the same particles in another store order
    // give other bits in the tiled pass, though not on other threads
    CHECK_FALSE(same_bits(a, run<Scene>(tiles_shuffled, steps)));
    CHECK_FALSE(same_bits(a, run<Scene>(ids, steps)));
    CHECK(same_bits(a, run<Scene>({.order = sum_order::tiles, .threads = 2, .sort = false}, steps)));
    // The differences are rounding, which a dense bed amplifies (it is
    // chaotic): early in the fall the three runs agree to within 1e-9 m
    // (a few millionths of a diameter; a few ulps of a position in the bed
    // alone, more where the wings push), and by the end particles differ
    // visibly in either comparison alike.
    constexpr std::size_t n = 400;
    constexpr std::uint64_t early = 1000;
    const auto a_early = run<Scene>(tiles, early);
    const real d_ids = largest_position_difference(a_early, run<Scene>(ids, early), n);
    const real d_shuffled = largest_position_difference(a_early, run<Scene>(tiles_shuffled, early), n);
    MESSAGE("largest position difference after " << early << " steps: tiles vs ids " << d_ids
                                               << " m, tiles vs tiles on a shuffled store " << d_shuffled << " m");
    CHECK(d_ids < 1e-9);
    CHECK(d_shuffled < 1e-9);
}
