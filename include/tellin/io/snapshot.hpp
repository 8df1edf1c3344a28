#pragma once
// Snapshots for post-processing and ParaView: one HDF5 file per output time
// with the particles and contacts, plus an XDMF 3 sidecar that describes it.
//
//   /time, /step                         scalars
//   /particles/position     N x 3        m
//   /particles/velocity     N x 3        m/s
//   /particles/angular_velocity N x 3    rad/s (scenes with rotation only)
//   /particles/radius       N            m
//   /particles/id           N   uint64
//   /particles/vertex       N   int32    0..N-1, XDMF connectivity
//   /contacts/pair/id1, id2      M   uint64   particle ids (not indices:
//                                             indices change at every sort)
//   /contacts/pair/point         M x 3  contact point
//   /contacts/pair/normal_force  M x 3  on particle id1, along n (id2 -> id1)
//   /contacts/pair/tangential_force M x 3  on particle id1
//   /contacts/pair/vertex        M   int32  0..M-1, XDMF connectivity
//   /contacts/boundary/particle_id  B  uint64
//   /contacts/boundary/boundary     B  int32  walls 0..W-1, then body parts
//   /contacts/boundary/force        B x 3  on the particle
//   /boundaries/vertex      K x 3        the walls (clipped to the domain) and
//   /boundaries/triangle    3T  int32    body parts as one triangle mesh
//   /boundaries/boundary    T   int32    (io/boundary_mesh.hpp), with the
//                                        boundary index of the contacts;
//                                        attribute "names": one per index
//   /bodies/frame_origin    NB x 3       rigid bodies' frame origin (m),
//   /bodies/s, /bodies/s_dot NB          their free coordinate and its rate
//
// The sidecar (same path, extension .xdmf) holds a Polyvertex grid of the
// particles, when there are pair contacts one of the contact points, and a
// Triangle grid of the boundaries (colour it by "boundary").
// It names the .h5 by a path relative to itself, so a moved or copied output
// folder still opens. write_xdmf_series() makes one temporal collection over
// many snapshot files (File > Open in ParaView, then play).
//
// Snapshots are written as `.tmp` and renamed, so a viewer or a crash never
// sees a half-written file; unlike checkpoints they are not fsync'ed (they are
// frequent, and losing the last one to a power cut costs nothing).
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/io/boundary_mesh.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/parameters_io.hpp>
#include <tellin/io/text_file.hpp>

#include <fmt/core.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>
#include <vector>

namespace tellin::io {

inline constexpr const char* snapshot_format_name = "tellin-snapshot";
inline constexpr int snapshot_format_version = 1;

/// What a sidecar needs to know about one snapshot file.
struct snapshot_layout {
    std::uint64_t particles = 0;
    std::uint64_t pair_contacts = 0;
    std::uint64_t boundary_contacts = 0;
    std::uint64_t boundary_vertices = 0, boundary_triangles = 0;
    bool angular_velocity = false;
    double time = 0;
    std::uint64_t step = 0;
};

/// Read the sizes and time of a snapshot file written by write_snapshot.
/// Refuse an open file that is not a snapshot (every snapshot reader's first step).
inline void require_snapshot_format(const hdf5_file& f, const std::string& h5_path) {
    if (!f.has_attribute("/", "format") || f.read_attribute<std::string>("/", "format") != snapshot_format_name)
        throw io_error(
            fmt::format("'{}' is not a tellin snapshot (no format = '{}' attribute)", h5_path, snapshot_format_name));
}

inline snapshot_layout read_snapshot_layout(const std::string& h5_path) {
    const hdf5_file f = hdf5_file::open(h5_path);
    require_snapshot_format(f, h5_path);
    snapshot_layout l;
    l.particles = f.dims("particles/position").at(0);
    l.pair_contacts = f.dims("contacts/pair/point").at(0);
    l.boundary_contacts = f.dims("contacts/boundary/force").at(0);
    l.angular_velocity = f.exists("particles/angular_velocity");
    if (f.exists("boundaries/vertex")) {  // snapshots written before the boundary mesh have none
        l.boundary_vertices = f.dims("boundaries/vertex").at(0);
        l.boundary_triangles = f.dims("boundaries/boundary").at(0);
    }
    l.time = f.read_scalar<double>("time");
    l.step = f.read_scalar<std::uint64_t>("step");
    return l;
}

namespace detail {

inline std::string xml_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

/// `target` relative to the directory of `from_file` (generic '/' form), so
/// the sidecar keeps working when the folder moves.
inline std::string relative_to_file(const std::string& target, const std::string& from_file) {
    namespace fs = std::filesystem;
    const fs::path t = fs::absolute(target).lexically_normal();
    const fs::path base = fs::absolute(from_file).lexically_normal().parent_path();
    fs::path rel = t.lexically_relative(base);
    if (rel.empty()) rel = t;
    return rel.generic_string();
}

/// <DataItem> for dataset `name` of the file `h5` (already relative), with
/// `n` rows and `cols` columns (0 = 1-D).
inline std::string xdmf_item(const std::string& ind, const std::string& h5, const std::string& name, std::uint64_t n,
                             int cols, const char* number_type, int precision) {
    const std::string dims = cols ? fmt::format("{} {}", n, cols) : fmt::format("{}", n);
    return fmt::format(
        "{}<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:/{}</DataItem>\n", ind,
        dims, number_type, precision, xml_escape(h5), name);
}

inline std::string xdmf_attribute(const std::string& ind, const std::string& h5, const char* label,
                                  const std::string& dataset, std::uint64_t n, bool vector, const char* number_type,
                                  int precision) {
    return fmt::format("{}<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n", ind, label,
                       vector ? "Vector" : "Scalar") +
           xdmf_item(ind + "  ", h5, dataset, n, vector ? 3 : 0, number_type, precision) + ind + "</Attribute>\n";
}

/// One Uniform Polyvertex grid: `n` points at `points`, with attributes.
/// Each point is its own vertex cell, so glyph filters and the point
/// Gaussian representation work directly.
inline std::string xdmf_point_grid(const std::string& ind, const char* grid_name, double time, std::uint64_t n,
                                   const std::string& h5, const std::string& points, const std::string& vertices,
                                   const std::string& attributes) {
    std::string g = fmt::format("{}<Grid Name=\"{}\" GridType=\"Uniform\">\n", ind, grid_name);
    g += fmt::format("{}  <Time Value=\"{}\"/>\n", ind, time);
    // The connectivity is explicit: ParaView's Xdmf3 readers make no cells
    // for a Polyvertex topology without one (points, but nothing to render).
    g += fmt::format("{}  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\">\n", ind,
                     n);
    g += xdmf_item(ind + "    ", h5, vertices, n, 0, "Int", 4);
    g += fmt::format("{}  </Topology>\n", ind);
    g += fmt::format("{}  <Geometry GeometryType=\"XYZ\">\n", ind);
    g += xdmf_item(ind + "    ", h5, points, n, 3, "Float", 8);
    g += fmt::format("{}  </Geometry>\n", ind);
    g += attributes;
    g += fmt::format("{}</Grid>\n", ind);
    return g;
}

inline std::string xdmf_particle_grid(const std::string& ind, const snapshot_layout& l, const std::string& h5) {
    const std::string a = ind + "  ";
    const auto n = l.particles;
    std::string attrs = xdmf_attribute(a, h5, "velocity", "particles/velocity", n, true, "Float", 8);
    if (l.angular_velocity)
        attrs += xdmf_attribute(a, h5, "angular_velocity", "particles/angular_velocity", n, true, "Float", 8);
    attrs += xdmf_attribute(a, h5, "radius", "particles/radius", n, false, "Float", 8);
    // Declared Int 8: Xdmf3 has no 64-bit unsigned type and would read
    // "UInt 8" as 32 bits. HDF5 converts on reading; ids stay < 2^63.
    attrs += xdmf_attribute(a, h5, "id", "particles/id", n, false, "Int", 8);
    return xdmf_point_grid(ind, "particles", l.time, n, h5, "particles/position", "particles/vertex", attrs);
}

inline std::string xdmf_contact_grid(const std::string& ind, const snapshot_layout& l, const std::string& h5) {
    const std::string a = ind + "  ";
    const auto m = l.pair_contacts;
    std::string attrs = xdmf_attribute(a, h5, "normal_force", "contacts/pair/normal_force", m, true, "Float", 8);
    attrs += xdmf_attribute(a, h5, "tangential_force", "contacts/pair/tangential_force", m, true, "Float", 8);
    attrs += xdmf_attribute(a, h5, "id1", "contacts/pair/id1", m, false, "Int", 8);
    attrs += xdmf_attribute(a, h5, "id2", "contacts/pair/id2", m, false, "Int", 8);
    return xdmf_point_grid(ind, "contacts", l.time, m, h5, "contacts/pair/point", "contacts/pair/vertex", attrs);
}

/// The walls and body parts: a Triangle grid with the boundary index per cell.
inline std::string xdmf_boundary_grid(const std::string& ind, const snapshot_layout& l, const std::string& h5) {
    std::string g = fmt::format("{}<Grid Name=\"boundaries\" GridType=\"Uniform\">\n", ind);
    g += fmt::format("{}  <Time Value=\"{}\"/>\n", ind, l.time);
    g += fmt::format("{}  <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n", ind, l.boundary_triangles);
    g += xdmf_item(ind + "    ", h5, "boundaries/triangle", 3 * l.boundary_triangles, 0, "Int", 4);
    g += fmt::format("{}  </Topology>\n{}  <Geometry GeometryType=\"XYZ\">\n", ind, ind);
    g += xdmf_item(ind + "    ", h5, "boundaries/vertex", l.boundary_vertices, 3, "Float", 8);
    g += fmt::format("{}  </Geometry>\n", ind);
    g += fmt::format("{}  <Attribute Name=\"boundary\" AttributeType=\"Scalar\" Center=\"Cell\">\n", ind);
    g += xdmf_item(ind + "    ", h5, "boundaries/boundary", l.boundary_triangles, 0, "Int", 4);
    g += fmt::format("{}  </Attribute>\n{}</Grid>\n", ind, ind);
    return g;
}

/// 0, 1, ..., n-1: the Polyvertex connectivity (one vertex cell per point).
inline std::vector<index_t> vertex_list(std::size_t n) {
    std::vector<index_t> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = index_t(k);
    return v;
}

inline std::string xdmf_document(const std::string& body) {
    return "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n" +
           body + "  </Domain>\n</Xdmf>\n";
}

inline void write_text_atomically(const std::string& path, const std::string& text) {
    write_text_atomic(path, text, /*durable=*/false);
}

}  // namespace detail

/// The sidecar path of a snapshot: the same path with extension .xdmf.
inline std::string xdmf_sidecar_path(const std::string& h5_path) {
    return std::filesystem::path(h5_path).replace_extension(".xdmf").string();
}

/// Write the XDMF description of one snapshot file at `xdmf_path`.
inline void write_xdmf(const snapshot_layout& l, const std::string& h5_path, const std::string& xdmf_path) {
    const std::string h5 = detail::relative_to_file(h5_path, xdmf_path);
    std::string body = detail::xdmf_particle_grid("    ", l, h5);
    // A zero-sized grid is left out: ParaView's legacy Xdmf2 reader fails on
    // empty arrays, and a single frame gains nothing from it.
    if (l.pair_contacts > 0) body += detail::xdmf_contact_grid("    ", l, h5);
    if (l.boundary_triangles > 0) body += detail::xdmf_boundary_grid("    ", l, h5);
    detail::write_text_atomically(xdmf_path, detail::xdmf_document(body));
}

/// Write particles and contacts of `s` to `h5_path` (atomically) and the
/// XDMF sidecar next to it. The contact forces are those of the last step,
/// which must have recorded them (s.config.record_pair_forces): otherwise
/// tellin::error, and no file is written. `describe(file)` adds what the
/// scenario knows beside the scene (its declared configuration under
/// /parameters: io/parameters_io.hpp).
template <class Scene, class Describe>
void write_snapshot(const Scene& s, const std::string& h5_path, Describe&& describe) {
    const auto& P = s.particles;
    const std::size_t n = P.local_count();
    snapshot_layout l;
    l.particles = n;
    l.angular_velocity = Scene::has_rotation;
    l.time = s.time;
    l.step = s.step_count;

    // Owned particles only: ghosts (if any) belong to another rank's file.
    auto owned = [n](const auto& a) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        return std::vector<T>(a.begin(), a.begin() + std::ptrdiff_t(n));
    };

    std::vector<particle_id> id1, id2;
    std::vector<vec3> point, fn, ft;
    s.for_each_pair_contact([&](std::size_t i, std::size_t j, const vec3& c, const vec3& n_force, const vec3& t_force) {
        id1.push_back(P.id[i]);
        id2.push_back(P.id[j]);
        point.push_back(c);
        fn.push_back(n_force);
        ft.push_back(t_force);
    });
    std::vector<particle_id> b_particle;
    std::vector<index_t> b_index;
    std::vector<vec3> b_force;
    s.for_each_boundary_contact([&](std::size_t i, std::size_t b, const vec3& f) {
        b_particle.push_back(P.id[i]);
        b_index.push_back(index_t(b));
        b_force.push_back(f);
    });
    l.pair_contacts = id1.size();
    l.boundary_contacts = b_particle.size();
    const triangle_mesh mesh = boundary_mesh(s);
    l.boundary_vertices = mesh.vertex.size();
    l.boundary_triangles = mesh.triangles();

    detail::atomic_output out(h5_path);
    {
        hdf5_file f = hdf5_file::create_in_memory(out.temp_path());
        // every dataset carries its SI unit ("1": a count or an index), docs/guide/output.md
        auto put = [&f](const std::string& path, const char* units, const auto& data) {
            f.write(path, data);
            f.write_attribute(path, "units", std::string(units));
        };
        f.write_attribute("/", "format", std::string(snapshot_format_name));
        f.write_attribute("/", "format_version", snapshot_format_version);
        f.write_scalar("time", double(s.time));
        f.write_scalar("step", std::uint64_t(s.step_count));
        f.write_attribute("time", "units", std::string("s"));
        describe(f);  // first: the scene's own parameters below are the values it ran with
        write_scene_parameters(f, s);
        put("particles/position", "m", owned(P.x));
        put("particles/velocity", "m/s", owned(P.v));
        if constexpr (Scene::has_rotation) put("particles/angular_velocity", "rad/s", owned(P.rot.w));
        put("particles/radius", "m", owned(P.radius));
        put("particles/id", "1", owned(P.id));
        put("particles/vertex", "1", detail::vertex_list(n));
        put("contacts/pair/id1", "1", id1);
        put("contacts/pair/id2", "1", id2);
        put("contacts/pair/point", "m", point);
        put("contacts/pair/normal_force", "N", fn);
        put("contacts/pair/tangential_force", "N", ft);
        put("contacts/pair/vertex", "1", detail::vertex_list(id1.size()));
        put("contacts/boundary/particle_id", "1", b_particle);
        put("contacts/boundary/boundary", "1", b_index);
        put("contacts/boundary/force", "N", b_force);
        // rigid bodies' pose: the frame origin and the free coordinate along its axis
        std::vector<vec3> body_origin;
        std::vector<double> body_s, body_s_dot;
        if constexpr (requires { s.bodies; })
            std::apply(
                [&](const auto&... b) {
                    (([&] {
                         if constexpr (requires {
                                           b.s;
                                           b.s_dot;
                                           b.frame_origin();
                                       }) {
                             body_origin.push_back(b.frame_origin());
                             body_s.push_back(double(b.s));
                             body_s_dot.push_back(double(b.s_dot));
                         }
                     }()),
                     ...);
                },
                s.bodies);
        if (!body_s.empty()) {
            put("bodies/frame_origin", "m", body_origin);
            put("bodies/s", "m", body_s);
            put("bodies/s_dot", "m/s", body_s_dot);
        }
        if (mesh.triangles() > 0) {
            put("boundaries/vertex", "m", mesh.vertex);
            put("boundaries/triangle", "1", mesh.triangle);
            put("boundaries/boundary", "1", mesh.boundary);
            std::string names;
            for (const auto& n : mesh.names) names += (names.empty() ? "" : ",") + n;
            f.write_attribute("boundaries", "names", names);
        }
        f.close();
    }
    out.commit(/*durable=*/false);
    write_xdmf(l, h5_path, xdmf_sidecar_path(h5_path));
}

/// The snapshot of `s` alone (no scenario attributes).
template <class Scene>
void write_snapshot(const Scene& s, const std::string& h5_path) {
    write_snapshot(s, h5_path, [](hdf5_file&) {});
}

/// One XDMF file over many snapshots: a temporal collection of the particle
/// grids and one of the contact grids. Paths inside are relative to
/// `xdmf_path`. A snapshot without pair contacts keeps an empty contact grid
/// in the series (otherwise a viewer would show the previous frame's
/// contacts); ParaView's Xdmf3 readers show it as empty, the legacy XDMF
/// (Xdmf2) reader logs an error for that frame and shows nothing.
/// With `times` empty, each file's stored time is used.
inline void write_xdmf_series(const std::vector<std::string>& h5_files, const std::vector<double>& times,
                              const std::string& xdmf_path) {
    if (!times.empty() && h5_files.size() != times.size())
        fail("write_xdmf_series: {} snapshot files but {} times", h5_files.size(), times.size());
    std::string particles, contacts, boundaries;
    bool any_contacts = false, any_boundaries = false;
    for (std::size_t k = 0; k < h5_files.size(); ++k) {
        snapshot_layout l = read_snapshot_layout(h5_files[k]);
        if (!times.empty()) l.time = times[k];
        const std::string h5 = detail::relative_to_file(h5_files[k], xdmf_path);
        particles += detail::xdmf_particle_grid("      ", l, h5);
        contacts += detail::xdmf_contact_grid("      ", l, h5);
        any_contacts = any_contacts || l.pair_contacts > 0;
        if (l.boundary_triangles > 0) boundaries += detail::xdmf_boundary_grid("      ", l, h5);
        any_boundaries = any_boundaries || l.boundary_triangles > 0;
    }
    std::string body = "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" +
                       particles + "    </Grid>\n";
    if (any_contacts)
        body += "    <Grid Name=\"contacts\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" + contacts +
                "    </Grid>\n";
    if (any_boundaries)
        body += "    <Grid Name=\"boundaries\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" + boundaries +
                "    </Grid>\n";
    detail::write_text_atomically(xdmf_path, detail::xdmf_document(body));
}

}  // namespace tellin::io
