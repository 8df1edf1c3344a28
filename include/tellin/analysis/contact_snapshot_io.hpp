#pragma once
// A contact network read back from a snapshot file (tellin::io); the network
// and its analyses need no HDF5: contact_snapshot.hpp.
#include <tellin/analysis/contact_snapshot.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/snapshot.hpp>

#include <cstddef>
#include <string>
#include <unordered_map>

namespace tellin::analysis {

/// The contact network of a snapshot file (format "tellin-snapshot"): contacts name
/// particles by id, mapped here to the row of /particles/position.
inline contact_snapshot read_contacts(const std::string& path) {
    const io::hdf5_file f = io::hdf5_file::open(path);
    io::require_snapshot_format(f, path);
    contact_snapshot c;
    c.time = f.read_scalar<double>("time");
    c.position = f.read<vec3>("particles/position");
    const auto ids = f.read<particle_id>("particles/id");
    std::unordered_map<particle_id, std::size_t> row;
    row.reserve(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) row.emplace(ids[k], k);
    auto index = [&](particle_id id) {
        const auto it = row.find(id);
        if (it == row.end())
            throw io_error("'" + path + "': contact names particle id " + std::to_string(id) +
                           ", not in /particles/id");
        return it->second;
    };
    const auto id1 = f.read<particle_id>("contacts/pair/id1");
    const auto id2 = f.read<particle_id>("contacts/pair/id2");
    const auto pt = f.read<vec3>("contacts/pair/point");
    const auto fn = f.read<vec3>("contacts/pair/normal_force");
    const auto ft = f.read<vec3>("contacts/pair/tangential_force");
    for (std::size_t k = 0; k < id1.size(); ++k)
        c.add_pair(index(id1[k]), index(id2[k]), pt[k], (fn[k] + ft[k]).norm());
    const auto bp = f.read<particle_id>("contacts/boundary/particle_id");
    const auto bi = f.read<index_t>("contacts/boundary/boundary");
    for (std::size_t k = 0; k < bp.size(); ++k) {
        c.boundary_particle.push_back(index(bp[k]));
        c.boundary.push_back(std::size_t(bi[k]));
    }
    return c;
}

}  // namespace tellin::analysis
