// tellin-probe (scenarios/probe/probe.cpp) as a user runs it: its JSON
// object has exactly the documented keys, head-on elastic Hertz (A_gamma = 0)
// rebounds with e = 1 within 1e-4, and bad input exits with code 2 and a
// message naming the value.
#include <doctest/doctest.h>

#include <array>
#include <cstdio>
#include <map>
#include <regex>
#include <string>
#include <sys/wait.h>

#ifndef TELLIN_PROBE_EXE
#error "TELLIN_PROBE_EXE must name the tellin-probe executable"
#endif

namespace {
struct run_result {
    int code;
    std::string output;  // stdout and stderr
};

run_result run_probe(const std::string& args) {
    const std::string cmd = std::string("\"") + TELLIN_PROBE_EXE + "\" " + args + " 2>&1";
    std::FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    std::string out;
    std::array<char, 4096> buf{};
    while (std::fgets(buf.data(), int(buf.size()), p)) out += buf.data();
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The probe prints one flat JSON object of numbers / null: "key": value pairs.
std::map<std::string, std::string> parse_flat_json(const std::string& s) {
    std::map<std::string, std::string> kv;
    const std::regex pair_re(R"re("([a-z_]+)"\s*:\s*([-+0-9.eE]+|null))re");
    for (auto it = std::sregex_iterator(s.begin(), s.end(), pair_re); it != std::sregex_iterator(); ++it)
        kv[(*it)[1]] = (*it)[2];
    return kv;
}

const char* const keys[] = {"restitution_normal",       "restitution_tangential", "rebound_angle_deg",
                            "rebound_angular_velocity", "contact_duration",       "max_overlap",
                            "max_normal_force",         "steps"};
}  // namespace

TEST_CASE("tellin-probe --json: exactly the documented keys") {
    const auto r = run_probe("--json --radius2 0.5e-3 --angle 30");
    REQUIRE(r.code == 0);
    const auto kv = parse_flat_json(r.output);
    for (const char* k : keys) CHECK_MESSAGE(kv.count(k) == 1, "missing key " << k << " in " << r.output);
    CHECK(kv.size() == std::size(keys));
    CHECK(r.output.front() == '{');
    CHECK(std::stod(kv.at("contact_duration")) > 0);
    CHECK(std::stod(kv.at("max_overlap")) > 0);
}

TEST_CASE("tellin-probe: head-on elastic Hertz rebounds with e = 1 (sphere-sphere and wall)") {
    for (const char* partner : {"--radius2 0.5e-3", "--radius2 wall"}) {
        const auto r = run_probe(std::string("--json --contact.dissipation 0 ") + partner);
        REQUIRE(r.code == 0);
        const auto kv = parse_flat_json(r.output);
        const double e = std::stod(kv.at("restitution_normal"));
        MESSAGE(partner << ": 1 - e = " << 1 - e);
        CHECK(std::abs(e - 1) < 1e-4);
        CHECK(kv.at("restitution_tangential") == "null");  // no tangential motion head-on
    }
}

TEST_CASE("tellin-probe: unknown flags and non-physical values exit with code 2, naming the value") {
    const std::pair<const char*, const char*> bad[] = {
        {"--no-such-flag 1", "no-such-flag"}, {"--radius1 -1e-3", "radius1"}, {"--radius2 -1e-3", "radius2"},
        {"--contact.youngs_modulus 0", "contact.youngs_modulus = 0"},
        {"--contact.poisson_ratio 0.6", "contact.poisson_ratio = 0.6"},
        {"--nu -1.5", "contact.poisson_ratio = -1.5"},  // an old spelling, the new one named
        {"--speed 0", "speed = 0"},            {"--angle 90", "angle = 90"},    {"--angle -5", "angle = -5"},
        {"--contact.mu -0.1", "contact.mu = -0.1"},            {"--dt 0", "dt = 0"},            {"--dt -2e-6", "dt = -2e-06"},
        {"--law nope", "nope"},                {"--friction nope", "nope"},     {"--integrator nope", "nope"},
        {"--radius2 big", "big"},              {"--restitution 1.5", "restitution = 1.5"},
        // issue 18: an overflowing speed and a step count that cannot be stored
        {"--speed 1e308", "speed = 1e+308"},   {"--speed inf", "speed = inf"},
        {"--steps-per-collision 1000000000", "steps-per-collision = 1000000000 is out of range"},
        {"--dt 1e-15", "at most"},
    };
    for (auto [args, named] : bad) {
        const auto r = run_probe(args);
        CHECK_MESSAGE(r.code == 2, args << " -> exit " << r.code << ": " << r.output);
        CHECK_MESSAGE(r.output.find(named) != std::string::npos, args << " -> " << r.output);
    }
}
