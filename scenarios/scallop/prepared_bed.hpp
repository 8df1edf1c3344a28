#pragma once
// Prepared beds, shared by every case whose bed-shaping parameters are the
// same: <beds>/<variant>_<preset>_<digest>.h5, the digest of the canonical
// text of those parameters (run_directory.hpp: identify), beside a .toml
// that lists them. The bed's packing fraction and coordination number are
// measured once, when it is prepared, and kept in it. A bed is prepared under
// an flock on <name>.lock: a second case asking for it waits and then reads
// it. Beds are checkpoints, so their bytes (io/file_bytes.hpp) and their
// checksum are verified on load (a bed written before byte trailers is
// verified by its checksum and rewritten with one); a bed in a folder this
// process cannot write is read without the lock. A bed
// being prepared checkpoints as <name>.preparing.h5 (every
// --run.checkpoint_interval and on SIGTERM/SIGINT): a preparation stopped
// at any moment goes on from there, to the same bed bit for bit.
#include <tellin/app/directory_lock.hpp>
#include <tellin/app/progress.hpp>
#include <tellin/io/checkpoint.hpp>
#include <tellin/io/text_file.hpp>

#include <filesystem>
#include <string>

#include <unistd.h>

#include "scallop/case.hpp"
#include "scallop/run_directory.hpp"

namespace scallop {

/// Everything a prepared bed keeps besides the scene: the parameters that
/// shaped it and its packing fraction and coordination number, measured once,
/// when it was prepared.
struct bed_record {
    std::string parameters;
    double phi0 = 0, coordination = 0;
    template <class Archive>
    void serialize(Archive& ar) {
        ar.text("bed_parameters", parameters);
        ar.value("bed/phi0", phi0);
        ar.value("bed/coordination", coordination);
    }
};

/// The prepared bed of this case in `s`: read from the beds folder, or
/// prepared and written there. A bed being prepared by another process is
/// waited for (its lock), not prepared twice.
/// <beds>/<variant>_<preset>_<digest of the bed-shaping keys>, without ".h5".
inline std::string bed_stem(const run_config& c, const preset& p, const case_identity& id) {
    return fmt::format("{}_{}_{}", c.variant, p.name, id.bed_digest.substr(id.bed_digest.find(':') + 1));
}
inline std::string bed_path(const run_config& c, const preset& p, const case_identity& id) {
    return c.beds + "/" + bed_stem(c, p, id) + ".h5";
}

template <class Scene>
bed_record obtain_bed(Scene& s, const run_config& c, const preset& p, const geometry& g, const case_identity& id,
                      double& preparation_wall) {
    const std::string name = bed_stem(c, p, id);
    const std::string path = bed_path(c, p, id), tag = "bed/" + c.variant;
    bed_record bed;
    // A file of this name made with other parameters (a digest collision, a hand-made copy) is refused.
    auto require_parameters = [&](const std::string& found, const std::string& file, const char* what) {
        if (found != id.bed_text)
            throw tellin::io_error(
                fmt::format("{} '{}' holds other parameters than its name says; delete it to "
                            "prepare the bed from the start",
                            what, file));
    };
    auto read_bed = [&] {  // true if its bytes were verified against their trailer (io/file_bytes.hpp)
        tellin::io::checkpoint_reader r(path, tag);
        tellin::io::read_checkpoint(s, r, bed);
        require_parameters(bed.parameters, path, "prepared bed");
        return r.bytes_verified();
    };
    // A finished bed is renamed into place whole and never changes: in a
    // folder this process cannot write (a shared, read-only --beds) it is only read.
    if (fs::exists(path) && ::access(c.beds.c_str(), W_OK) != 0) {
        const bool verified = read_bed();
        fmt::print("reusing prepared bed {} (read-only folder{})\n", path,
                   verified ? "" : "; written before byte digests, verified by its checksum and kept as it is");
        return bed;
    }
    tellin::app::directory_lock lock(c.beds, name + ".lock", tellin::app::directory_lock::mode::wait, [&] {
        fmt::print("waiting for bed {}: another process is preparing it\n", path);
        std::fflush(stdout);
    });
    const std::string preparing = c.beds + "/" + name + ".preparing.h5", preparing_tag = "preparing/" + c.variant;
    if (fs::exists(path)) {
        if (!read_bed()) {
            // written before byte trailers: verified by its contents' checksum,
            // now rewritten with one (the same contents), under the bed's lock
            tellin::io::write_checkpoint(s, path, tag, bed);
            fmt::print("prepared bed {}: written before byte digests; verified by its checksum and rewritten with one\n",
                       path);
        }
        fs::remove(preparing);  // left by a process stopped between the bed's rename and this removal
        fmt::print("reusing prepared bed {}\n", path);
        return bed;
    }
    // A preparation stopped earlier goes on from its checkpoint (same bits as in one go).
    preparation_state st{.parameters = id.bed_text};
    if (fs::exists(preparing)) {
        tellin::io::read_checkpoint(s, preparing, preparing_tag, st);
        require_parameters(st.parameters, preparing, "the checkpoint of a bed preparation");
    }
    const preparation_checkpoints ck{
        .checkpoint = [&](preparation_state now) { tellin::io::write_checkpoint(s, preparing, preparing_tag, now); },
        .interval_s = c.checkpoint_interval,
        .where = preparing};
    preparation_wall = prepare(s, c, p, g, st, ck);
    // a bed that lost its particles through a wall or holds overlaps past any
    // law's validity is not written (its preparation checkpoint stays)
    if (const auto why = out_of_bounds(s.removed_outside, s.particles.size(), largest_overlap_ratio(s), c,
                                       "the prepared bed");
        !why.empty())
        throw tellin::state_error(why);
    const auto stats = measure_bed(s, g, p.diameter);
    bed = {id.bed_text, stats.phi, stats.coordination};
    tellin::io::write_checkpoint(s, path, tag, bed);
    tellin::io::write_text_atomic(
        c.beds + "/" + name + ".toml",
        fmt::format("# prepared bed {}.h5\nphi0 = {}\ncoordination = {}\nparameters = '''\n{}'''\n", name, bed.phi0,
                    bed.coordination, bed.parameters));
    fs::remove(preparing);
    fs::remove(preparing + ".tmp");  // a checkpoint being written when a process was killed
    fmt::print("prepared bed written to {} ({:.1f} s)\n", path, preparation_wall);
    return bed;
}

}  // namespace scallop
