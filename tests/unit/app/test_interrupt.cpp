// app/interrupt.hpp: SIGTERM recorded, exit code 143.
#include <doctest/doctest.h>
#include <tellin/app/interrupt.hpp>

#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

using namespace tellin;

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
