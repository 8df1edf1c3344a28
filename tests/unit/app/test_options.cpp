// app/options.hpp: defaults < config file < flags, errors, the run identity.
#include <doctest/doctest.h>
#include <tellin/app/options.hpp>
#include <tellin/io/digest.hpp>
#include <tellin/particles/store.hpp>

#include <filesystem>
#include <fstream>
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

TEST_CASE("options: defaults < config file < flags; unknown keys and out-of-range values are errors") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / "tellin_options_test";
    fs::create_directories(dir);
    auto parse = [&](std::vector<std::string> args, double& mu, int& n) {
        app::options o("prog", "test");
        o.add("contact.mu", mu, "friction", 0, 10);
        o.add("n", n, "count", 1, 100);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        return o.parse(int(argv.size()), argv.data());
    };
    std::ofstream(dir / "ok.toml") << "n = 5\n[contact]\nmu = 0.3\n";
    std::ofstream(dir / "bad.toml") << "n = 5\nbogus = 1\n";
    std::ofstream(dir / "wrong.toml") << "n = 'five'\n";
    double mu = 0.4;
    int n = 3;
    CHECK(parse({"prog"}, mu, n));
    CHECK(mu == 0.4);
    CHECK(parse({"prog", "--config", (dir / "ok.toml").string()}, mu, n));
    CHECK(mu == 0.3);
    CHECK(n == 5);
    CHECK(parse({"prog", "--config", (dir / "ok.toml").string(), "--n", "7"}, mu, n));
    CHECK(n == 7);
    CHECK_THROWS_WITH_AS(parse({"prog", "--config", (dir / "bad.toml").string()}, mu, n), doctest::Contains("bogus"), input_error);
    CHECK_THROWS_WITH_AS(parse({"prog", "--config", (dir / "wrong.toml").string()}, mu, n), doctest::Contains("wrong type"), input_error);
    CHECK_THROWS_WITH_AS(parse({"prog", "--contact.mu", "-1"}, mu, n), doctest::Contains("out of range [0, 10]"), input_error);
    CHECK_THROWS_AS(parse({"prog", "--nonsense", "1"}, mu, n), input_error);
    CHECK_THROWS_AS(parse({"prog", "--n", "x"}, mu, n), input_error);
    CHECK_THROWS_AS(parse({"prog", "--config", (dir / "missing.toml").string()}, mu, n), input_error);
    fs::remove_all(dir);
}
