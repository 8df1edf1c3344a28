// fig03_coarse_grain: phase-averaged coarse-grained fields of a swimmer run
// in the swimmer's frame (paper section 3.3, figures 3 and 10), from its
// snapshots snap_c<k>_<stroke>_<theta>deg.h5.
//
// For each wing angle and stroke, the snapshots of cycles >= --first-cycle
// are accumulated on one grid fixed in the swimmer's frame (each frame's
// grid shifted by the swimmer's position y_s; velocities stay lab-frame):
// exact sphere-bin overlap weighting (analysis/coarse_grain.hpp, Strobl et
// al. 2016), packing fraction, velocity and gamma_dot = sqrt(2 D':D') of the
// deviatoric 3D strain rate. The bins a wing (or another swimmer part)
// intersects are masked exactly (separating-axis test against the part's box
// taken from the snapshot's boundary mesh, analysis/box_overlap.hpp).
//
//   fig03_coarse_grain RUN_DIR --angles 29,50,71 --out DIR [--bin-diameters 2] [--layers 3]
//
// Writes DIR/fields_<stroke>_<theta>deg.h5 (+ .xdmf, ParaView) and
// DIR/midplane_<stroke>_<theta>deg.csv: the bin layer through the hubs'
// depth, one row per bin: x, y relative to the hub centre (m), phi, ux, uy,
// uz (m/s), gamma_dot (1/s), valid, masked, frames.
#include <tellin/analysis/box_overlap.hpp>
#include <tellin/analysis/coarse_grain.hpp>
#include <tellin/analysis/coarse_grain_io.hpp>
#include <tellin/analysis/particle_frame_io.hpp>
#include <tellin/app/main.hpp>
#include <tellin/app/options.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/text_file.hpp>

#include <fmt/core.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace an = tellin::analysis;
using tellin::vec3;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::size_t pos = 0;
    while (pos <= s.size() && !s.empty()) {
        const std::size_t end = std::min(s.find(sep, pos), s.size());
        out.push_back(s.substr(pos, end - pos));
        pos = end + 1;
    }
    return out;
}

struct snapshot_extras {
    double s = 0;                  // swimmer position along y
    vec3 origin = vec3::Zero();    // its frame origin (hub centre) at s
    vec3 lo, hi;                   // the container, from the wall mesh
    std::vector<an::oriented_box> parts;  // the swimmer's plate parts, lab frame
};

snapshot_extras read_extras(const std::string& path) {
    const auto f = tellin::io::hdf5_file::open(path);
    if (!f.exists("bodies/s") || !f.exists("boundaries/vertex"))
        tellin::fail("'{}' has no swimmer pose or boundary mesh (a snapshot written before they were added)", path);
    snapshot_extras e;
    e.s = f.read<double>("bodies/s").at(0);
    e.origin = f.read<vec3>("bodies/frame_origin").at(0);
    const auto v = f.read<vec3>("boundaries/vertex");
    const auto tri = f.read<std::int32_t>("boundaries/triangle");
    const auto id = f.read<std::int32_t>("boundaries/boundary");
    const auto names = split(f.read_attribute<std::string>("boundaries", "names"), ',');
    e.lo = vec3::Constant(1e30);
    e.hi = vec3::Constant(-1e30);
    std::vector<std::vector<vec3>> pts(names.size());
    for (std::size_t t = 0; t < id.size(); ++t)
        for (int c = 0; c < 3; ++c) pts.at(std::size_t(id[t])).push_back(v[std::size_t(tri[3 * t + c])]);
    for (std::size_t b = 0; b < names.size(); ++b) {
        const bool wall = names[b] == "bottom" || names[b].rfind("x_", 0) == 0 || names[b].rfind("y_", 0) == 0;
        if (wall) {
            for (const auto& p : pts[b]) e.lo = e.lo.cwiseMin(p), e.hi = e.hi.cwiseMax(p);
        } else if (pts[b].size() == 36) {  // a plate: 12 triangles of box corners
            e.parts.push_back(an::box_from_corners(pts[b]));
        }
    }
    return e;
}

}  // namespace

int main(int argc, char** argv) {
    std::string run_dir, out_dir, angles_text = "29,50,71";
    double bin_diameters = an::default_bin_diameters;
    int layers = 3, first_cycle = 1;
    tellin::app::options opt("fig03_coarse_grain", "Phase-averaged coarse-grained fields of a swimmer run");
    opt.cli().add_option("run", run_dir, "the run directory (with snap_c<k>_<stroke>_<theta>deg.h5)")->required();
    opt.add("out", out_dir, "output directory");
    opt.add("angles", angles_text, "wing angles (deg, comma list)");
    opt.add("bin-diameters", bin_diameters, "bin edge in mean particle diameters", 0.25, 20);
    opt.add("layers", layers, "bin layers in z, centred on the hubs' depth (0 = the whole container)", 0, 1000);
    opt.add("first-cycle", first_cycle, "the first cycle averaged (the first is a transient)", 0, 1000);
    return tellin::app::guarded_main("fig03_coarse_grain", [&] {
        if (!opt.parse(argc, argv)) return 0;
        if (out_dir.empty()) tellin::fail("--out is required");
        fs::create_directories(out_dir);
        const std::regex name_re(R"(snap_c(\d+)_(opening|closing)_([0-9.]+)deg\.h5)");
        for (const auto& item : split(angles_text, ',')) {
            const double angle = std::stod(item);
            for (const std::string stroke : {"opening", "closing"}) {
                std::vector<std::string> files;
                for (const auto& e : fs::directory_iterator(run_dir)) {
                    std::smatch m;
                    const std::string n = e.path().filename().string();
                    if (std::regex_match(n, m, name_re) && std::stoi(m[1]) >= first_cycle && m[2] == stroke &&
                        std::abs(std::stod(m[3]) - angle) < 1e-6)
                        files.push_back(e.path().string());
                }
                std::sort(files.begin(), files.end());
                if (files.empty()) tellin::fail("{}: no snapshots at {} deg {} in cycles >= {}", run_dir, angle, stroke, first_cycle);
                const snapshot_extras first = read_extras(files.front());
                const vec3 hub0 = first.origin - vec3(0, first.s, 0);  // the hub centre at s = 0
                an::particle_frame f0 = an::read_particle_frame(files.front());
                double mean_r = 0;
                for (double r : f0.radius) mean_r += r / double(f0.size());
                const double bin = bin_diameters * 2 * mean_r;
                const vec3 size = first.hi - first.lo;
                const double depth = layers > 0 ? layers * bin : size.z();
                const vec3 centre(hub0.x(), hub0.y(), layers > 0 ? hub0.z() : first.lo.z() + size.z() / 2);
                const an::grid g = an::grid::centred(centre, vec3(size.x(), size.y(), depth), bin);
                an::field_accumulator acc(g);
                for (const auto& file : files) {
                    const auto e = read_extras(file);
                    acc.add(an::read_particle_frame(file), vec3(0, e.s, 0));
                }
                const auto F = acc.finish();
                // masked: bins that a swimmer part (in the swimmer's frame) intersects
                std::vector<std::uint8_t> masked(g.size(), 0);
                for (auto part : first.parts) {
                    part.centre -= vec3(0, first.s, 0);
                    for (tellin::index_t k = 0; k < g.n[2]; ++k)
                        for (tellin::index_t j = 0; j < g.n[1]; ++j)
                            for (tellin::index_t i = 0; i < g.n[0]; ++i)
                                if (an::intersects(part, g.lower(i, j, k), g.lower(i, j, k) + g.bin)) masked[g.index(i, j, k)] = 1;
                }
                const std::string tag = fmt::format("{}_{:g}deg", stroke, angle);
                an::write_fields(F, (fs::path(out_dir) / ("fields_" + tag + ".h5")).string());
                const tellin::index_t kmid = g.layer(2, hub0.z());
                std::string csv = "x_rel,y_rel,phi,ux,uy,uz,gamma_dot,valid,masked,frames\n";
                for (tellin::index_t j = 0; j < g.n[1]; ++j)
                    for (tellin::index_t i = 0; i < g.n[0]; ++i) {
                        const std::size_t b = g.index(i, j, kmid);
                        const vec3 c = g.centre(i, j, kmid) - hub0;
                        csv += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{}\n", c.x(), c.y(), F.phi[b],
                                           F.velocity[b].x(), F.velocity[b].y(), F.velocity[b].z(), F.gamma_dot[b],
                                           int(F.valid[b]), int(masked[b]), F.frames);
                    }
                tellin::io::write_text_atomic((fs::path(out_dir) / ("midplane_" + tag + ".csv")).string(), csv, false);
                fmt::print("{} {:g} deg: {} frames, grid {} x {} x {} bins of {:.3g} mm, {} masked\n", stroke, angle, F.frames,
                           g.n[0], g.n[1], g.n[2], bin * 1e3, std::count(masked.begin(), masked.end(), 1));
            }
        }
        return 0;
    });
}
