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
//
// The identity is the digest of the canonical text of every key that
// changes the result (roles result and run_result, declared in
// run_config::info), after the preset's defaults are filled in, so
// `--stroke.period 0` and `--stroke.period 0.5` at a preset of T = 0.5 s are
// the same run.
#include <tellin/app/options.hpp>
#include <tellin/core/build_info.hpp>
#include <tellin/core/error.hpp>
#include <tellin/io/digest.hpp>
#include <tellin/io/text_file.hpp>

#include <fmt/core.h>
#include <toml++/toml.h>

#include <filesystem>
#include <set>
#include <string>

namespace scallop {

namespace fs = std::filesystem;

struct case_identity {
    std::string text;    // canonical "key = value" lines of the result keys
    std::string digest;  // digest_of_text(text)
    std::string bed_text, bed_digest;  // the same for the keys that shape the prepared bed
    std::string config_toml;           // the effective configuration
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
        if (name == ".lock" || name == "replaced" || name == "log.txt" || e.path().extension() == ".tmp") continue;
        out.push_back(e.path());
    }
    return out;
}

/// Move every output of `dir` into dir/replaced/<n>/ (n = 1, 2, ...) and say
/// so; returns the folder ("" when there was nothing to move).
inline std::string set_aside(const std::string& dir, const std::string& why) {
    const auto outputs = run_outputs(dir);
    if (outputs.empty()) return "";
    int n = 1;
    while (fs::exists(fs::path(dir) / "replaced" / std::to_string(n))) ++n;
    const fs::path to = fs::path(dir) / "replaced" / std::to_string(n);
    fs::create_directories(to);
    for (const auto& p : outputs) fs::rename(p, to / p.filename());
    fmt::print("{}: the earlier outputs of {} were moved to {}\n", why, dir, to.string());
    return to.string();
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
inline void write_run_record(const run_paths& paths, const case_identity& id, const std::string& status,
                             double cycles_done, std::int64_t cycles) {
    std::string text = fmt::format(
        "# tellin-swimmer run record (run.h5 holds the authoritative copy inside its checksum)\n"
        "status = \"{}\"\ncycles_done = {:.6f}\ncycles = {}\nidentity_digest = \"{}\"\nbed_digest = \"{}\"\n"
        "build = {}\nidentity_text = '''\n{}'''\n",
        status, cycles_done, cycles, id.digest, id.bed_digest,
        [&] {
            std::ostringstream o;
            o << toml::value<std::string>(tellin::build_description());
            return o.str();
        }(),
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
    id.summary_config = opt.to_toml("config");
    return id;
}

}  // namespace scallop
