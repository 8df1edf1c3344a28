// fig06_reversal: the retardation after every wing reversal of a swimmer run
// (paper section 3.4, figure 6b, c): from the reversal at t_rev (end of
// opening kT + T/2, end of closing (k + 1)T) to the first instant the
// swimmer's velocity takes the sign of the new stroke, dt_R and dy_R
// (analysis/kinematics.hpp: retardation_after, sub-step zero crossing and
// Hermite-interpolated y).
//
//   fig06_reversal RUN_DIR/series.h5 --period 0.05 [--length 0.015]
//
// Prints CSV: cycle,stroke,t_reversal_over_T,dt_R_over_T,dy_R_over_L,found
// where stroke is the one that just ended (opening or closing).
#include <tellin/analysis/kinematics.hpp>
#include <tellin/app/main.hpp>
#include <tellin/app/options.hpp>
#include <tellin/io/hdf5_file.hpp>

#include <fmt/core.h>

#include <string>
#include <vector>

int main(int argc, char** argv) {
    std::string series;
    double period = 0, length = 15e-3;
    tellin::app::options opt("fig06_reversal", "Retardation dt_R, dy_R after each wing reversal of a swimmer run");
    opt.cli().add_option("series", series, "the run's series.h5")->required();
    opt.add("period", period, "stroke period T (s)", 1e-6, 1e3);
    opt.add("length", length, "wing length L (m)", 1e-6, 1);
    return tellin::app::guarded_main("fig06_reversal", [&] {
        if (!opt.parse(argc, argv)) return 0;
        const auto f = tellin::io::hdf5_file::open(series);
        const auto t = f.read<double>("t"), y = f.read<double>("y"), v = f.read<double>("ydot");
        const tellin::analysis::trajectory tr{t, y, v};
        fmt::print("cycle,stroke,t_reversal_over_T,dt_R_over_T,dy_R_over_L,found\n");
        int k = 0;
        for (const auto& c : tellin::analysis::retardations(tr, period)) {
            for (const auto& [name, r] : {std::pair{"opening", c.after_opening}, std::pair{"closing", c.after_closing}})
                fmt::print("{},{},{:.9g},{:.9g},{:.9g},{}\n", k, name, r.t_reversal / period, r.dt / period,
                           r.dy / length, r.found ? 1 : 0);
            ++k;
        }
        return 0;
    });
}
