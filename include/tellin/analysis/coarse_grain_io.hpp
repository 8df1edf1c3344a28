#pragma once
// Output of coarse-grained fields (coarse_grain.hpp): a plane slice as a 2-D
// array or CSV (figure 3 shows the x-y mid-plane of the swimmer, z = hub
// depth), and the full 3-D fields as HDF5 with an XDMF sidecar that ParaView
// opens as a regular grid with cell-centred attributes (figure 10), and a
// temporal collection over several such files (write_fields_series).
//
// HDF5 layout (arrays in C order, x fastest, as grid::index):
//   /grid/origin, /grid/bin   3        m, the grid's placement as written
//   /grid/counts              3 int32  nx ny nz
//   /fields/phi               nz x ny x nx
//   /fields/velocity          nz x ny x nx x 3   m/s
//   /fields/gamma_dot         nz x ny x nx       1/s, sqrt(2 D':D')
//   /fields/valid             nz x ny x nx uint8
//   attributes on /: format = "tellin-fields", frames, time
#include <tellin/analysis/coarse_grain.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/snapshot.hpp>

#include <fmt/core.h>

#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace tellin::analysis {

inline constexpr const char* fields_format_name = "tellin-fields";

/// One plane of bins: the layer along `axis` containing a coordinate. The
/// in-plane axes are (u, w) = (x, y) for axis z, (x, z) for y, (y, z) for x;
/// arrays are nu x nw with u fastest.
struct field_slice {
    int axis = 2;
    index_t layer = 0;
    real coordinate = 0;                // centre of the layer along `axis`
    std::array<int, 2> in_plane{0, 1};  // axes u, w
    index_t nu = 0, nw = 0;
    std::vector<real> u, w;  // bin-centre coordinates along u (nu) and w (nw)
    std::vector<real> phi, gamma_dot;
    std::vector<vec3> velocity;
    std::vector<std::uint8_t> valid;
    [[nodiscard]] std::size_t at(index_t iu, index_t iw) const { return std::size_t(iu) + std::size_t(nu) * iw; }
};

/// The slice of `f` through coordinate `c` along `axis` (0, 1, 2).
inline field_slice slice(const coarse_fields& f, int axis, real c) {
    const grid& g = f.grid;
    if (axis < 0 || axis > 2) fail("slice: axis {} is not 0, 1 or 2", axis);
    const index_t l = g.layer(axis, c);
    if (l < 0)
        fail("slice: coordinate {} along axis {} is outside the grid [{}, {}]", c, axis, g.origin[axis],
             g.origin[axis] + g.n[axis] * g.bin[axis]);
    field_slice s;
    s.axis = axis;
    s.layer = l;
    s.coordinate = g.origin[axis] + (l + 0.5) * g.bin[axis];
    s.in_plane = axis == 2 ? std::array<int, 2>{0, 1} : axis == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{1, 2};
    const int a = s.in_plane[0], b = s.in_plane[1];
    s.nu = g.n[a];
    s.nw = g.n[b];
    for (index_t t = 0; t < s.nu; ++t) s.u.push_back(g.origin[a] + (t + 0.5) * g.bin[a]);
    for (index_t t = 0; t < s.nw; ++t) s.w.push_back(g.origin[b] + (t + 0.5) * g.bin[b]);
    for (index_t iw = 0; iw < s.nw; ++iw)
        for (index_t iu = 0; iu < s.nu; ++iu) {
            std::array<index_t, 3> ijk{};
            ijk[axis] = l;
            ijk[a] = iu;
            ijk[b] = iw;
            const std::size_t k = g.index(ijk[0], ijk[1], ijk[2]);
            s.phi.push_back(f.phi[k]);
            s.gamma_dot.push_back(f.gamma_dot[k]);
            s.velocity.push_back(f.velocity[k]);
            s.valid.push_back(f.valid[k]);
        }
    return s;
}

/// The slice as CSV, one row per bin: bin-centre x, y, z (grid frame plus
/// `shift`), phi, ux, uy, uz, gamma_dot, valid.
inline void write_slice_csv(const field_slice& s, const std::string& path, const vec3& shift = vec3::Zero()) {
    std::string text = "x,y,z,phi,ux,uy,uz,gamma_dot,valid\n";
    for (index_t iw = 0; iw < s.nw; ++iw)
        for (index_t iu = 0; iu < s.nu; ++iu) {
            vec3 p;
            p[s.axis] = s.coordinate;
            p[s.in_plane[0]] = s.u[std::size_t(iu)];
            p[s.in_plane[1]] = s.w[std::size_t(iw)];
            p += shift;
            const std::size_t k = s.at(iu, iw);
            const vec3& v = s.velocity[k];
            text += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", p.x(), p.y(), p.z(),
                                s.phi[k], v.x(), v.y(), v.z(), s.gamma_dot[k], int(s.valid[k]));
        }
    io::detail::write_text_atomically(path, text);
}

namespace detail {

/// Write an N-d block of scalars (C order) as dataset `name`.
template <class S>
void write_block(io::hdf5_file& f, const std::string& name, const std::vector<hsize_t>& dims, const S* data) {
    io::h5_handle space = io::h5_dataspace_handle(H5Screate_simple(int(dims.size()), dims.data(), nullptr));
    if (!space) f.fail(fmt::format("cannot create a dataspace for '{}'", name));
    io::h5_handle d = f.create_dataset(name, io::detail::native_type<S>(), space.get());
    if (H5Dwrite(d.get(), io::detail::native_type<S>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
        f.fail(fmt::format("cannot write dataset '{}'", name));
}

inline std::string cell_attribute(const std::string& ind, const std::string& h5, const char* name, const char* dataset,
                                  const std::array<index_t, 3>& n, bool vector, const char* type, int precision) {
    const std::string dims = fmt::format("{} {} {}{}", n[2], n[1], n[0], vector ? " 3" : "");
    return fmt::format(
        "{0}<Attribute Name=\"{1}\" AttributeType=\"{2}\" Center=\"Cell\">\n"
        "{0}  <DataItem Dimensions=\"{3}\" NumberType=\"{4}\" Precision=\"{5}\" Format=\"HDF\">{6}:/{7}</DataItem>\n"
        "{0}</Attribute>\n",
        ind, name, vector ? "Vector" : "Scalar", dims, type, precision, io::detail::xml_escape(h5), dataset);
}

/// One Uniform grid element for a fields file: a 3DCoRectMesh (node counts,
/// origin and spacing in z y x order) with the cell-centred attributes.
inline std::string fields_grid_xml(const std::string& ind, const std::string& h5, const vec3& origin, const vec3& bin,
                                   const std::array<index_t, 3>& n, double time) {
    std::string g = fmt::format(
        "{0}<Grid Name=\"fields\" GridType=\"Uniform\">\n"
        "{0}  <Time Value=\"{1}\"/>\n"
        "{0}  <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{2} {3} {4}\"/>\n"
        "{0}  <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
        "{0}    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{5:.17g} {6:.17g} "
        "{7:.17g}</DataItem>\n"
        "{0}    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{8:.17g} {9:.17g} "
        "{10:.17g}</DataItem>\n"
        "{0}  </Geometry>\n",
        ind, time, n[2] + 1, n[1] + 1, n[0] + 1, origin.z(), origin.y(), origin.x(), bin.z(), bin.y(), bin.x());
    const std::string a = ind + "  ";
    g += cell_attribute(a, h5, "phi", "fields/phi", n, false, "Float", 8);
    g += cell_attribute(a, h5, "velocity", "fields/velocity", n, true, "Float", 8);
    g += cell_attribute(a, h5, "gamma_dot", "fields/gamma_dot", n, false, "Float", 8);
    g += cell_attribute(a, h5, "valid", "fields/valid", n, false, "UChar", 1);
    g += ind + "</Grid>\n";
    return g;
}

}  // namespace detail

/// Write `f` to `h5_path` (atomically) and its XDMF sidecar (same path,
/// extension .xdmf). The grid is placed at grid.origin + shift (pass the
/// swimmer's offset to see the fields where the swimmer was in the lab;
/// zero keeps the swimmer's frame). `time` is shown by ParaView.
inline void write_fields(const coarse_fields& f, const std::string& h5_path, const vec3& shift = vec3::Zero(),
                         double time = 0) {
    const grid& g = f.grid;
    const vec3 origin = g.origin + shift;
    const std::vector<hsize_t> dims{hsize_t(g.n[2]), hsize_t(g.n[1]), hsize_t(g.n[0])};
    const std::vector<hsize_t> vdims{hsize_t(g.n[2]), hsize_t(g.n[1]), hsize_t(g.n[0]), 3};
    io::detail::atomic_output out(h5_path);
    {
        io::hdf5_file h = io::hdf5_file::create_in_memory(out.temp_path());
        h.write_attribute("/", "format", std::string(fields_format_name));
        h.write_attribute("/", "frames", std::uint64_t(f.frames));
        h.write_attribute("/", "time", time);
        h.write("grid/origin", std::vector<double>{origin.x(), origin.y(), origin.z()});
        h.write("grid/bin", std::vector<double>{g.bin.x(), g.bin.y(), g.bin.z()});
        h.write("grid/counts", std::vector<std::int32_t>{g.n[0], g.n[1], g.n[2]});
        detail::write_block(h, "fields/phi", dims, f.phi.data());
        static_assert(sizeof(vec3) == 3 * sizeof(double));
        detail::write_block(h, "fields/velocity", vdims, reinterpret_cast<const double*>(f.velocity.data()));
        detail::write_block(h, "fields/gamma_dot", dims, f.gamma_dot.data());
        detail::write_block(h, "fields/valid", dims, f.valid.data());
        h.close();
    }
    out.commit(/*durable=*/false);

    const std::string xdmf_path = io::xdmf_sidecar_path(h5_path);
    const std::string h5 = io::detail::relative_to_file(h5_path, xdmf_path);
    io::detail::write_text_atomically(
        xdmf_path, io::detail::xdmf_document(detail::fields_grid_xml("    ", h5, origin, g.bin, g.n, time)));
}

/// Read a fields file written by write_fields back: the grid (placed where
/// it was written, shift included), the fields, the frame count. Refuses a
/// file of another format or with arrays of another shape than its grid.
inline coarse_fields read_fields(const std::string& h5_path, double* time = nullptr) {
    const io::hdf5_file h = io::hdf5_file::open(h5_path);
    if (!h.has_attribute("/", "format") || h.read_attribute<std::string>("/", "format") != fields_format_name)
        throw io_error(fmt::format("'{}' is not a tellin fields file (no format = '{}')", h5_path, fields_format_name));
    const auto o = h.read<double>("grid/origin"), b = h.read<double>("grid/bin");
    const auto n = h.read<std::int32_t>("grid/counts");
    if (o.size() != 3 || b.size() != 3 || n.size() != 3) h.fail("grid/origin, bin, counts must have 3 entries");
    coarse_fields f;
    f.grid.origin = vec3(o[0], o[1], o[2]);
    f.grid.bin = vec3(b[0], b[1], b[2]);
    f.grid.n = {n[0], n[1], n[2]};
    f.frames = std::size_t(h.read_attribute<std::uint64_t>("/", "frames"));
    if (time) *time = h.read_attribute<double>("/", "time");
    const std::size_t cells = f.grid.size();
    auto block = [&](const char* name, hid_t type, void* out, const std::vector<hsize_t>& want) {
        if (h.dims(name) != want) h.fail(fmt::format("'{}' does not have the grid's shape", name));
        auto d = h.open_dataset(name);
        if (H5Dread(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
            h.fail(fmt::format("cannot read '{}'", name));
    };
    const std::vector<hsize_t> dims{hsize_t(n[2]), hsize_t(n[1]), hsize_t(n[0])};
    f.phi.resize(cells);
    f.velocity.resize(cells);
    f.gamma_dot.resize(cells);
    f.valid.resize(cells);
    block("fields/phi", H5T_NATIVE_DOUBLE, f.phi.data(), dims);
    block("fields/velocity", H5T_NATIVE_DOUBLE, f.velocity.data(), {dims[0], dims[1], dims[2], 3});
    block("fields/gamma_dot", H5T_NATIVE_DOUBLE, f.gamma_dot.data(), dims);
    block("fields/valid", H5T_NATIVE_UINT8, f.valid.data(), dims);
    return f;
}

/// One XDMF temporal collection over several fields files (e.g. one per
/// wing angle, to step through a stroke in ParaView). With `times` empty,
/// each file's stored time is used. Paths are relative to `xdmf_path`.
inline void write_fields_series(const std::vector<std::string>& h5_files, const std::vector<double>& times,
                                const std::string& xdmf_path) {
    if (!times.empty() && times.size() != h5_files.size())
        fail("write_fields_series: {} files but {} times", h5_files.size(), times.size());
    std::string grids;
    for (std::size_t k = 0; k < h5_files.size(); ++k) {
        const io::hdf5_file h = io::hdf5_file::open(h5_files[k]);
        if (!h.has_attribute("/", "format") || h.read_attribute<std::string>("/", "format") != fields_format_name)
            throw io_error(
                fmt::format("'{}' is not a tellin fields file (no format = '{}')", h5_files[k], fields_format_name));
        const auto o = h.read<double>("grid/origin"), b = h.read<double>("grid/bin");
        const auto n = h.read<std::int32_t>("grid/counts");
        if (o.size() != 3 || b.size() != 3 || n.size() != 3) h.fail("grid/origin, bin, counts must have 3 entries");
        const double t = times.empty() ? h.read_attribute<double>("/", "time") : times[k];
        grids += detail::fields_grid_xml("      ", io::detail::relative_to_file(h5_files[k], xdmf_path),
                                         vec3(o[0], o[1], o[2]), vec3(b[0], b[1], b[2]), {n[0], n[1], n[2]}, t);
    }
    io::detail::write_text_atomically(xdmf_path,
                                      io::detail::xdmf_document("    <Grid Name=\"fields\" GridType=\"Collection\" "
                                                                "CollectionType=\"Temporal\">\n" +
                                                                grids + "    </Grid>\n"));
}

}  // namespace tellin::analysis
