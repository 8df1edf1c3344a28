// app/progress.hpp: the rate and ETA of a run count only the steps this process ran.
#include <doctest/doctest.h>
#include <tellin/app/progress.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

using namespace tellin;

namespace {
/// Everything the bar printed to `f` so far.
std::string printed(std::FILE* f) {
    std::rewind(f);
    std::string text;
    for (int c; (c = std::fgetc(f)) != EOF;) text += char(c);
    return text;
}
/// The number printed before `unit` on the last line of `text`.
double value_before(const std::string& text, const std::string& unit) {
    const auto line = text.substr(text.rfind('[', text.size() - 2));
    const auto end = line.find(unit);
    const auto begin = line.rfind("  ", end - 2) + 2;
    return std::stod(line.substr(begin, end - begin));
}
}  // namespace

TEST_CASE("progress: a resumed run's rate and ETA are those of its own steps") {
    std::FILE* f = std::tmpfile();
    REQUIRE(f);
    const std::uint64_t first = 1'000'000, total = 2'000'000;
    app::progress bar("resumed", total, 0.0, f);
    bar.resumed_from(first);
    bar.update(first, 0.0, 0, true);
    // no step run yet here: no rate to give an ETA from
    CHECK(printed(f).find("ETA unknown") != std::string::npos);
    CHECK(value_before(printed(f), " steps/s") == 0);

    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    bar.update(first + 100, 0.0, 10, true);
    const std::string text = printed(f);
    const double rate = value_before(text, " steps/s");
    // 100 steps in >= 0.1 s: at most 1000 steps/s; counting the checkpoint's
    // million would give 1e7
    CHECK(rate > 0);
    CHECK(rate <= 1000);
    CHECK(value_before(text, " particle-steps/s") == doctest::Approx(10 * rate).epsilon(0.01));
    // the ETA is the rest at that rate: 999,900 steps at <= 1000 steps/s is >= 16 min
    const auto eta = text.substr(text.rfind("ETA ") + 4, 8);
    CHECK(eta >= std::string("00:16:39"));
    std::fclose(f);
}

TEST_CASE("progress: a finished run has no time left") {
    std::FILE* f = std::tmpfile();
    REQUIRE(f);
    app::progress bar("done", 10, 0.0, f);
    bar.update(10, 1.0, 0, true);
    CHECK(printed(f).find("ETA 00:00:00") != std::string::npos);
    CHECK(printed(f).find("step 10/10 (100.0%)") != std::string::npos);
    std::fclose(f);
}
