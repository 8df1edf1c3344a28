#pragma once
// The one place where scenario executables turn tellin's errors into exit
// codes: 2 for bad input (a value out of range, an unknown key, an unsafe
// time step), 3 for files (an unreadable checkpoint), 1 for anything else,
// each with "<program>: error: <message>" on stderr; 4 for a run whose state
// left its physical bounds (core/error.hpp: state_error); 128 + signal for a
// run stopped by SIGTERM, SIGINT or SIGHUP (app/interrupt.hpp). stdout and
// stderr are guarded first (app/standard_streams.hpp): a closed or broken
// stream never stops the program, its error messages included.
#include <tellin/app/interrupt.hpp>
#include <tellin/app/standard_streams.hpp>
#include <tellin/core/error.hpp>

#include <fmt/core.h>

#include <cstdio>
#include <exception>
#include <filesystem>

namespace tellin::app {

template <class Body>
int guarded_main(const char* program, Body&& body) noexcept {
    guard_standard_streams();
    try {
        return body();
    } catch (const interrupted& e) {
        fmt::print(stderr, "{}: stopped: {}\n", program, e.what());
        return exit_code_for(e.signal);
    } catch (const input_error& e) {
        fmt::print(stderr, "{}: error: {}\n", program, e.what());
        return 2;
    } catch (const io_error& e) {
        fmt::print(stderr, "{}: I/O error: {}\n", program, e.what());
        return 3;
    } catch (const state_error& e) {
        fmt::print(stderr, "{}: stopped: {}\n", program, e.what());
        return 4;
    } catch (const std::filesystem::filesystem_error& e) {  // a path too long, a folder that cannot be made
        fmt::print(stderr, "{}: I/O error: {}\n", program, e.what());
        return 3;
    } catch (const std::exception& e) {
        fmt::print(stderr, "{}: {}\n", program, e.what());
        return 1;
    }
}

}  // namespace tellin::app
