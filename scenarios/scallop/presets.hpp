#pragma once
// Presets of the scallop scenes. `full` is the paper (table 1). The smaller
// presets keep the regime (quasi-static, T_c/T < 1e-3, same wing geometry
// L = 15 mm, C = 1 mm, same contact law) and change, as stated:
//   - coarser particles (d), with the time step scaled in proportion (the
//     Hertz collision time scales with the particle size at fixed E, rho, v);
//   - a narrower and shallower container (W, H, H0 = H/2);
//   - a shorter period T and fewer cycles.
// L/d and S/d therefore shrink, and the paper shows dy/L depends on S/d: a
// coarse preset's displacement is expected to differ from the full one.
#include <string>
#include <tellin/core/error.hpp>

namespace scallop {

struct preset {
    std::string name;
    double diameter;     // mean particle diameter d (m); +/- 12 % uniform
    double width;        // W (m)
    double height;       // H (m)
    double depth;        // H0 (m)
    double dt;           // s
    double period;       // T (s)
    int cycles;
    double settle_max;   // s, cap on each settling phase
};

inline preset find_preset(const std::string& name) {
    //                name     d        W       H        H0        dt      T    cycles settle
    if (name == "tiny") return {"tiny", 3.0e-3, 50e-3, 45e-3, 22.5e-3, 3.0e-5, 0.5, 2, 0.6};
    if (name == "small") return {"small", 2.0e-3, 64e-3, 52e-3, 26e-3, 2.0e-5, 0.5, 3, 0.8};
    if (name == "medium") return {"medium", 1.5e-3, 80e-3, 65e-3, 32.5e-3, 1.5e-5, 1.0, 5, 1.0};
    if (name == "full") return {"full", 1.0e-3, 80e-3, 65e-3, 32.5e-3, 1.0e-5, 2.0, 5, 1.5};
    // for the scenario tests only: ~1,700 coarse spheres, seconds to prepare
    if (name == "ci") return {"ci", 4.0e-3, 52e-3, 36e-3, 18e-3, 4.0e-5, 0.2, 1, 0.3};
    tellin::fail("unknown preset '{}' (valid: tiny, small, medium, full, ci)", name);
}

}  // namespace scallop
