// The application layer of run directories: option roles and run identity,
// directory locks, writable checks, interrupt handling, insertion and domain
// checks of the library.
#include <doctest/doctest.h>

#include <tellin/app/directory_lock.hpp>
#include <tellin/app/interrupt.hpp>
#include <tellin/app/options.hpp>
#include <tellin/io/digest.hpp>
#include <tellin/particles/insertion.hpp>
#include <tellin/particles/store.hpp>
#include <tellin/plugins/hertz_viscoelastic.hpp>
#include <tellin/scene/scene.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

using namespace tellin;
namespace fs = std::filesystem;

namespace {
struct toy_config {
    double mu = 0.4, period = 0.5;
    std::int64_t cycles = 2;
    std::string out = "runs/x";
};
std::string identity_of(std::vector<std::string> args) {
    toy_config c;
    app::options opt("toy", "toy");
    opt.add("contact.mu", c.mu, "mu", 0, 10);
    opt.add("stroke.period", c.period, "T", 0, 100);
    opt.add("stroke.cycles", c.cycles, "cycles", 0, 1000);
    opt.add("out", c.out, "output");
    opt.role(app::key_role::extent, {"stroke.cycles"}).role(app::key_role::operational, {"out"});
    std::vector<char*> argv{const_cast<char*>("toy")};
    for (auto& a : args) argv.push_back(a.data());
    REQUIRE(opt.parse(int(argv.size()), argv.data()));
    return opt.canonical_text(app::key_role::result);
}
std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("options: the identity holds the result keys only, canonically") {
    const std::string base = identity_of({});
    CHECK(base == "contact.mu = 0.4\nstroke.period = 0.5\n");
    // extent and operational keys do not change it
    CHECK(identity_of({"--stroke.cycles", "7", "--out", "elsewhere"}) == base);
    // the same value written differently is the same identity
    CHECK(identity_of({"--contact.mu", "0.40"}) == base);
    CHECK(identity_of({"--contact.mu", "4e-1"}) == base);
    // a different value is another identity, and the difference is named
    const std::string other = identity_of({"--contact.mu", "0.1"});
    CHECK(io::digest_of_text(other) != io::digest_of_text(base));
    const auto diff = app::options::describe_differences(app::options::parse_canonical(base),
                                                         app::options::parse_canonical(other));
    CHECK(diff == "contact.mu = 0.4 there, 0.1 now");
    CHECK_THROWS_AS(app::options("t", "t").role(app::key_role::output, {"nope"}), std::logic_error);
}

TEST_CASE("directory_lock: one holder at a time; the kernel frees it when the holder dies") {
    const fs::path dir = fs::temp_directory_path() / ("tellin_lock_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    {
        app::directory_lock a(dir.string(), ".lock", app::directory_lock::mode::fail_if_held);
        CHECK(a.held());
        // flock locks belong to open file descriptions: a second open in this
        // process conflicts just as another process would
        const std::string msg = message_of(
            [&] { app::directory_lock b(dir.string(), ".lock", app::directory_lock::mode::fail_if_held); });
        CHECK(msg.find("in use by another process") != std::string::npos);
        CHECK(msg.find(std::to_string(::getpid())) != std::string::npos);
    }
    // released by the destructor
    CHECK_NOTHROW(app::directory_lock(dir.string(), ".lock", app::directory_lock::mode::fail_if_held));
    // a child that takes the lock and is killed with SIGKILL leaves it free
    const pid_t child = ::fork();
    if (child == 0) {
        app::directory_lock c(dir.string(), ".lock", app::directory_lock::mode::fail_if_held);
        ::pause();
        ::_exit(0);
    }
    ::usleep(200000);
    CHECK_THROWS_AS(app::directory_lock(dir.string(), ".lock", app::directory_lock::mode::fail_if_held), io_error);
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    CHECK_NOTHROW(app::directory_lock(dir.string(), ".lock", app::directory_lock::mode::fail_if_held));
    fs::remove_all(dir);
}

TEST_CASE("require_writable_directory: a read-only or missing folder fails before any work") {
    const fs::path dir = fs::temp_directory_path() / ("tellin_ro_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    CHECK_NOTHROW(app::require_writable_directory(dir.string(), "beds"));
    CHECK(fs::is_empty(dir));  // the probe file is gone
    CHECK(message_of([&] { app::require_writable_directory((dir / "nope").string(), "beds"); }).find("not a directory") !=
          std::string::npos);
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() != 0) {  // root writes anywhere; the scenario test covers it with a read-only mount
        CHECK(message_of([&] { app::require_writable_directory(dir.string(), "beds"); }).find("not writable") !=
              std::string::npos);
    }
    fs::permissions(dir, fs::perms::owner_all);
    fs::remove_all(dir);
}

TEST_CASE("interrupt: SIGTERM is recorded, not fatal, and maps to exit code 143") {
    app::install_interrupt_handlers();
    CHECK(app::interrupt_requested() == 0);
    std::raise(SIGTERM);
    CHECK(app::interrupt_requested() == SIGTERM);
    CHECK(app::exit_code_for(SIGTERM) == 143);
    CHECK(app::exit_code_for(SIGINT) == 130);
    CHECK_THROWS_AS(app::throw_if_interrupted("the test"), app::interrupted);
    app::detail::pending_signal = 0;
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGINT, SIG_DFL);
}

TEST_CASE("insert_random: a region smaller than a sphere is an error, not a sphere sticking out") {
    particle_store<false> store;
    polydisperse_spheres gen({.mean_diameter = 30e-3, .half_width = 0, .density = 1000, .seed = 1});
    const aabb box{vec3::Zero(), vec3::Constant(20e-3)};
    const std::string msg = message_of([&] { insert_random(store, gen, box, 1); });
    CHECK(msg.find("cannot hold a sphere of diameter") != std::string::npos);
    CHECK(store.local_count() == 0);
    polydisperse_spheres small({.mean_diameter = 5e-3, .half_width = 0, .density = 1000, .seed = 1});
    const auto rep = insert_random(store, small, box, 5);
    CHECK(rep.inserted == 5);
    for (std::size_t i = 0; i < store.local_count(); ++i) {
        CHECK((store.x[i].array() - store.radius[i] >= -1e-15).all());
        CHECK((store.x[i].array() + store.radius[i] <= 20e-3 + 1e-15).all());
    }
}

TEST_CASE("scene: a domain with lo > hi is refused; particles leaving it are counted, or an error") {
    using bed = scene<contact_model<plugins::hertz_viscoelastic, friction::frictionless>>;
    bed s;
    s.config.domain = {vec3::Constant(1), vec3::Constant(-1)};
    s.particles.add(vec3::Zero(), vec3::Zero(), 1e-3, 1000);
    CHECK(message_of([&] { s.initialize(); }).find("must be below hi") != std::string::npos);
    bed t;
    t.config.domain = {vec3::Constant(-0.01), vec3::Constant(0.01)};
    t.config.on_leaving_domain = bed::settings::outside_policy::count;
    t.particles.add(vec3(0.0095, 0, 0), vec3(10, 0, 0), 1e-3, 1000);  // leaves within a few steps
    t.particles.add(vec3(-0.005, 0, 0), vec3::Zero(), 1e-3, 1000);
    t.config.allow_unsafe_dt = true;
    t.initialize();
    t.run(200);
    CHECK(t.removed_outside == 1);
    CHECK(t.particles.local_count() == 1);
    bed u = bed{};
    u.config = t.config;
    u.config.on_leaving_domain = bed::settings::outside_policy::fail;
    u.particles.add(vec3(0.0095, 0, 0), vec3(10, 0, 0), 1e-3, 1000);
    u.initialize();
    CHECK(message_of([&] { u.run(200); }).find("left the domain") != std::string::npos);
}
