#pragma once
// The run directory of one swimmer case: its files, its identity and what to
// do with what an earlier run left there.
//
//   <out>/.lock        flock(2) held while a process works here
//   <out>/config.toml  the effective configuration (rerun with --config)
//   <out>/run.toml     status, identity and build, for people and scripts
//   <out>/run.h5       the checkpoint: scene state, run record and series
//   <out>/series.h5, summary.toml, final.h5, snap_*.h5, snapshots.xdmf
//   <out>/replaced/N/  outputs of an earlier run moved aside (--run.fresh,
//                      or a rerun the snapshot manifest needed)
//   <out>/.replacing   while outputs are being moved aside: where to; a move
//                      stopped part-way is finished by the next process
//                      (finish_set_aside), so it is never half-applied
//
// The identity is the digest of the canonical text of every key that
// changes the result (roles result and run_result, declared in
// run_config::info), after the preset's defaults are filled in, so
// `--stroke.period 0` and `--stroke.period 0.5` at a preset of T = 0.5 s are
// the same run.
#include <tellin/app/options.hpp>
#include <tellin/app/standard_streams.hpp>
#include <tellin/core/build_info.hpp>
#include <tellin/core/error.hpp>
#include <tellin/io/digest.hpp>
#include <tellin/io/file_bytes.hpp>
#include <tellin/io/text_file.hpp>

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

namespace scallop {

namespace fs = std::filesystem;

struct case_identity {
    std::string text;    // canonical "key = value" lines of the result keys
    std::string digest;  // digest_of_text(text)
    std::string bed_text, bed_digest;  // the same for the keys that shape the prepared bed
    std::string config_toml;           // the effective configuration, every key
    std::string rerun_toml;            // config.toml: what a rerun with --config needs (identify)
    std::string summary_config;        // the same as summary.toml's [config] table
};

struct run_paths {
    std::string dir;
    explicit run_paths(std::string d) : dir(std::move(d)) {}
    [[nodiscard]] std::string file(const std::string& name) const { return dir + "/" + name; }
    [[nodiscard]] std::string checkpoint() const { return file("run.h5"); }
    [[nodiscard]] std::string series() const { return file("series.h5"); }
    [[nodiscard]] std::string summary() const { return file("summary.toml"); }
    [[nodiscard]] std::string record() const { return file("run.toml"); }
    [[nodiscard]] std::string config() const { return file("config.toml"); }
};

/// The files of a run in `dir` other than the lock and the replaced/ folder.
inline std::vector<fs::path> run_outputs(const std::string& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const auto name = e.path().filename().string();
        // the lock, moved-aside runs, the sweep's log, and temporary files
        // (garbage by construction: every writer renames its own)
        if (name == ".lock" || name == ".replacing" || name == "replaced" || name == "log.txt" ||
            e.path().extension() == ".tmp")
            continue;
        out.push_back(e.path());
    }
    return out;
}

/// Move every output of `dir` into dir/replaced/<n>/ (n = 1, 2, ...) and say
/// so; returns the folder ("" when there was nothing to move).
/// The move itself: the checkpoint first (from then on nothing in `dir`
/// claims a run), then the rest; `dir`/.replacing names the folder until the
/// last file is moved.
inline void move_outputs(const std::string& dir, const fs::path& to) {
    fs::create_directories(to);
    auto outputs = run_outputs(dir);
    std::stable_partition(outputs.begin(), outputs.end(), [](const fs::path& p) { return p.filename() == "run.h5"; });
    for (const auto& p : outputs) fs::rename(p, to / p.filename());
    fs::remove(fs::path(dir) / ".replacing");
}

inline std::string set_aside(const std::string& dir, const std::string& why) {
    const auto outputs = run_outputs(dir);
    if (outputs.empty()) return "";
    int n = 1;
    while (fs::exists(fs::path(dir) / "replaced" / std::to_string(n))) ++n;
    const fs::path to = fs::path(dir) / "replaced" / std::to_string(n);
    tellin::io::write_text_atomic((fs::path(dir) / ".replacing").string(), to.filename().string() + "\n");
    move_outputs(dir, to);
    fmt::print("{}: the earlier outputs of {} were moved to {}\n", why, dir, to.string());
    return to.string();
}

/// A move of outputs aside that a stopped process left part-way (its
/// `.replacing` marker): finished, so that the directory holds either the old
/// run or none of it. Called first, under the directory's lock.
inline void finish_set_aside(const std::string& dir) {
    const fs::path marker = fs::path(dir) / ".replacing";
    if (!fs::exists(marker)) return;
    std::string name = tellin::io::read_text_file(marker.string());
    while (!name.empty() && (name.back() == '\n' || name.back() == ' ')) name.pop_back();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos)
        throw tellin::io_error(
            fmt::format("'{}' names no folder of replaced/ ('{}'); move the outputs aside yourself and remove it",
                        marker.string(), name));
    const fs::path to = fs::path(dir) / "replaced" / name;
    move_outputs(dir, to);
    fmt::print("{}: a move of its outputs to {} was stopped part-way; it is finished\n", dir, to.string());
}

/// Temporary files that a writer stopped by a kill left behind (every writer
/// renames its own, and none runs now: the directory's lock is held): removed.
inline void remove_stale_temporaries(const std::string& dir) {
    std::vector<std::string> removed;
    for (const fs::path& folder : {fs::path(dir), fs::path(dir) / "probes"}) {
        std::error_code ec;
        if (!fs::is_directory(folder, ec)) continue;
        for (const auto& e : fs::directory_iterator(folder))
            if (e.path().extension() == ".tmp" && e.is_regular_file()) {
                fs::remove(e.path());
                removed.push_back(e.path().filename().string());
            }
    }
    if (!removed.empty())
        fmt::print("removed {} temporary file(s) that a stopped process left ({}{})\n", removed.size(), removed.front(),
                   removed.size() > 1 ? ", ..." : "");
}

/// Why the output `path` is not the one the run record holds ("" if it is):
/// missing, damaged, or other bytes than those written.
inline std::string output_differs(const std::string& path, const std::string& recorded) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return "it is missing";
    try {
        const auto b = tellin::io::check_file_bytes(path, "output");
        if (!b.has_trailer) return "it has no byte digest";
        if (b.digest != recorded) return fmt::format("its bytes hash to {}, the run record's to {}", b.digest, recorded);
    } catch (const tellin::io_error& e) {
        return e.what();
    }
    return "";
}


/// The identity text stored in run.toml ("" if there is none); a malformed
/// file is an io_error naming it and the line.
inline std::string identity_in_record(const std::string& path) {
    toml::table t;
    try {
        t = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        throw tellin::io_error(fmt::format("run record '{}' is malformed: {} (line {}); move it away or use --run.fresh",
                                           path, e.description(), e.source().begin.line));
    }
    const auto text = t["identity_text"].value<std::string>();
    if (!text) throw tellin::io_error(fmt::format("run record '{}' has no identity_text; move it away or use --run.fresh", path));
    return *text;
}

/// The error for a directory that holds another run.
[[noreturn]] inline void refuse_other_run(const std::string& dir, const std::string& where, const std::string& old_text,
                                          const std::string& new_text) {
    const auto diff = tellin::app::options::describe_differences(tellin::app::options::parse_canonical(old_text),
                                                                 tellin::app::options::parse_canonical(new_text));
    tellin::fail("'{}' holds another run ({}): {}. Use a new --out directory, or --run.fresh true to move the old "
                 "outputs aside and start over",
                 dir, where, diff.empty() ? "its identity differs" : diff);
}

/// run.toml: what the directory holds, written whole.
/// A TOML string of `s`.
inline std::string toml_string(const std::string& s) {
    std::ostringstream o;
    o << toml::value<std::string>(s);
    return o.str();
}

/// run.toml: what the directory holds, written whole. A standard stream lost
/// during the run (a closed terminal, a reader that quit) is noted in it.
inline void write_run_record(const run_paths& paths, const case_identity& id, const std::string& status,
                             double cycles_done, std::int64_t cycles) {
    const std::string lost = tellin::app::lost_streams_text();
    std::string text = fmt::format(
        "# tellin-swimmer run record (run.h5 holds the authoritative copy inside its checksum)\n"
        "status = \"{}\"\ncycles_done = {:.6f}\ncycles = {}\nidentity_digest = \"{}\"\nbed_digest = \"{}\"\n"
        "build = {}\n{}identity_text = '''\n{}'''\n",
        status, cycles_done, cycles, id.digest, id.bed_digest, toml_string(tellin::build_description()),
        lost.empty() ? "" : "output_lost = " + toml_string(lost + " (what was written to it after that is dropped)") + "\n",
        id.text);
    tellin::io::write_text_atomic(paths.record(), text);
}

/// The run's identity from the result and run_result keys, the prepared
/// bed's from the result keys alone (roles: run_config::info).
inline case_identity identify(const tellin::app::options& opt) {
    using tellin::app::key_role;
    case_identity id;
    id.text = opt.canonical_text({key_role::result, key_role::run_result});
    id.digest = tellin::io::digest_of_text(id.text);
    id.bed_text = opt.canonical_text(key_role::result);
    id.bed_digest = tellin::io::digest_of_text(id.bed_text);
    id.config_toml = opt.to_toml();
    // config.toml, the file a user reruns with --config: the keys that make
    // the run and its outputs, and where it lives; never an action of one
    // invocation (run.fresh would discard the run at every rerun) nor a
    // setting of how this process works (the grid of domains, the checkpoint interval)
    id.rerun_toml = opt.to_toml("", [&](const std::string& key) {
        return opt.role_of(key) != key_role::operational || key == "out" || key == "beds";
    });
    id.summary_config = opt.to_toml("config");
    return id;
}

}  // namespace scallop
