// A user's executable with tellin's front end (tellin::app: CLI11, toml++):
// one option with a range, set from the command line.
#include <tellin/app/options.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    double mu = 0.4;
    long long steps = 10;
    tellin::app::options opts("consumer_app", "a consumer of tellin::app");
    opts.add("contact.mu", mu, "friction coefficient", 0.0, 10.0);
    opts.add("steps", steps, "steps to run", 1, 1e9);
    if (!opts.parse(argc, argv)) return 1;
    std::printf("steps=%lld mu=%g\n", steps, mu);
}
