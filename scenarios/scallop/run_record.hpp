#pragma once
// What a swimmer run directory knows about itself, kept inside its checkpoint
// (so it is covered by the checkpoint's checksum and can never disagree with
// the state it describes):
//
//   run_record     the identity (canonical text of every result-changing
//                  key, and its digest), the prepared bed it started from and
//                  that bed's measured phi0 and Z, the stroke's start, the
//                  requested outputs (snapshot manifest), the snapshots taken,
//                  wall times, and the build that wrote it;
//   series_store   the time series up to the checkpoint: series.h5 is
//                  rewritten from it, whole, at every checkpoint.
//
// A run resumes only a checkpoint with its own identity; the number of cycles
// is not part of it (a finished run asked for more continues), and the
// snapshot manifest is checked against what the directory holds
// (snapshots_covered).
#include <tellin/core/error.hpp>
#include <tellin/io/digest.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/time_series.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace scallop {

/// The pieces of `s` between separators ("" gives none): the lists the run
/// record keeps as one text (angles, snapshot file names).
inline std::vector<std::string> split_text(const std::string& s, char separator) {
    std::vector<std::string> out;
    std::size_t pos = 0;
    while (pos < s.size()) {
        const std::size_t end = std::min(s.find(separator, pos), s.size());
        out.push_back(s.substr(pos, end - pos));
        pos = end + 1;
    }
    return out;
}

/// The snapshots a run was asked for: wing angles (deg) in both strokes, in
/// the last `snapshot_cycles` of `cycles` cycles.
struct snapshot_manifest {
    std::vector<double> angles_deg;  // sorted
    std::int64_t snapshot_cycles = 0;
    std::int64_t cycles = 0;

    [[nodiscard]] bool takes_snapshots_in(std::int64_t cycle) const {
        return !angles_deg.empty() && cycle >= cycles - snapshot_cycles && cycle < cycles;
    }
    [[nodiscard]] std::string angles_text() const {
        std::string s;
        for (double a : angles_deg) s += fmt::format("{}{}", s.empty() ? "" : ",", a);
        return s;
    }
    static std::vector<double> parse_angles_text(const std::string& s) {
        std::vector<double> out;
        for (const auto& item : split_text(s, ',')) out.push_back(std::stod(item));
        return out;
    }
};

/// Which cycles the directory lacks for `want`: cycles already begun (cycle c
/// is begun when cycles_done > c) that `want` needs snapshots in, at an angle
/// `had` did not take there. Empty: what is there, plus what the rest of the
/// run will take, is what `want` asks for.
inline std::vector<std::int64_t> missing_snapshot_cycles(const snapshot_manifest& had, const snapshot_manifest& want,
                                                         double cycles_done) {
    std::vector<std::int64_t> missing;
    for (std::int64_t c = std::max<std::int64_t>(0, want.cycles - want.snapshot_cycles); c < want.cycles; ++c) {
        if (!(cycles_done > double(c)) || want.angles_deg.empty()) continue;
        bool have_all = had.takes_snapshots_in(c);
        for (double a : want.angles_deg)
            have_all = have_all && std::find(had.angles_deg.begin(), had.angles_deg.end(), a) != had.angles_deg.end();
        if (!have_all) missing.push_back(c);
    }
    return missing;
}

struct run_record {
    std::string identity;         // canonical "key = value" lines of the result keys
    std::string identity_digest;  // digest_of_text(identity)
    std::string bed_key;          // the prepared bed's digest
    std::string build;            // commit and target that wrote this checkpoint
    double t_start = 0;           // stroke start (simulated s)
    std::uint64_t step_start = 0;  // scene step count at the stroke start
    double phi0 = 0, coordination = 0;  // of the prepared bed, measured when it was prepared
    double preparation_wall_s = 0;      // wall time of the bed preparation (0 if reused)
    double stroke_wall_s = 0;           // wall time of the stroke loop, all sessions
    snapshot_manifest manifest;
    std::vector<std::string> snapshot_files;  // file names in the run directory
    std::vector<double> snapshot_times;       // s from the stroke start
    std::vector<double> probe_angles_deg;     // contact probes asked for (scallop/probes.hpp), sorted
    std::vector<std::string> probe_files;     // probes taken, in the run directory
    // Every output the run has written besides series.h5 (start.h5, final.h5,
    // snapshots, probes): file name and the digest of its bytes
    // (io/file_bytes.hpp), checked on every rerun (outputs_differ).
    std::vector<std::pair<std::string, std::string>> output_digests;
    double largest_overlap = 0;  // largest particle-particle overlap over the smaller radius, at the output rows

    /// Record `name`'s digest (replacing an earlier one of that name).
    void note_output(const std::string& name, const std::string& digest) {
        for (auto& [n, d] : output_digests)
            if (n == name) {
                d = digest;
                return;
            }
        output_digests.emplace_back(name, digest);
    }

    template <class Archive>
    void serialize(Archive& ar) {
        ar.text("identity", identity);
        ar.text("identity_digest", identity_digest);
        ar.text("bed_key", bed_key);
        ar.text("build", build);
        ar.value("run/t_start", t_start);
        ar.value("run/step_start", step_start);
        ar.value("run/phi0", phi0);
        ar.value("run/coordination", coordination);
        ar.value("run/preparation_wall_s", preparation_wall_s);
        ar.value("run/stroke_wall_s", stroke_wall_s);
        std::string angles = manifest.angles_text();
        ar.text("manifest_angles_deg", angles);
        ar.value("run/manifest_snapshot_cycles", manifest.snapshot_cycles);
        ar.value("run/manifest_cycles", manifest.cycles);
        std::string files;
        for (const auto& f : snapshot_files) files += (files.empty() ? "" : "\n") + f;
        ar.text("snapshot_files", files);
        ar.array("run/snapshot_times", snapshot_times);
        // Probes came later: a record written before them has taken none.
        std::string probe_angles = snapshot_manifest{probe_angles_deg, 0, 0}.angles_text();
        std::string probes;
        for (const auto& f : probe_files) probes += (probes.empty() ? "" : "\n") + f;
        bool has_probes = true;
        if constexpr (requires { ar.has_text(std::string()); }) has_probes = ar.has_text("probe_angles_deg");
        if (has_probes) {
            ar.text("probe_angles_deg", probe_angles);
            ar.text("probe_files", probes);
        }
        // Output digests came later still: a record without them claims no outputs' bytes.
        std::string outputs;
        for (const auto& [n, d] : output_digests) outputs += (outputs.empty() ? "" : "\n") + n + " " + d;
        bool has_outputs = true;
        if constexpr (requires { ar.has_text(std::string()); }) has_outputs = ar.has_text("output_digests");
        if (has_outputs) ar.text("output_digests", outputs);
        std::string overlap = fmt::format("{}", largest_overlap);  // as text: a record without it reads 0
        if (has_outputs) ar.text("largest_overlap", overlap);
        if (ar.loading()) {
            largest_overlap = has_outputs ? std::stod(overlap) : 0.0;
            output_digests.clear();
            for (const auto& line : split_text(has_outputs ? outputs : "", '\n')) {
                const auto space = line.rfind(' ');
                if (space == std::string::npos)
                    throw tellin::io_error(fmt::format("run record: output digest line '{}' has no digest", line));
                output_digests.emplace_back(line.substr(0, space), line.substr(space + 1));
            }
            probe_angles_deg = snapshot_manifest::parse_angles_text(has_probes ? probe_angles : "");
            probe_files = split_text(has_probes ? probes : "", '\n');
            manifest.angles_deg = snapshot_manifest::parse_angles_text(angles);
            snapshot_files = split_text(files, '\n');
            if (snapshot_files.size() != snapshot_times.size())
                throw tellin::io_error(fmt::format("run record: {} snapshot files but {} times", snapshot_files.size(),
                                                   snapshot_times.size()));
        }
    }
};

/// The run's time series, held whole in memory (a few hundred rows per cycle)
/// and stored in every checkpoint.
struct series_store {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> data;  // per column

    explicit series_store(std::vector<std::string> cols = {}) : columns(std::move(cols)), data(columns.size()) {}

    void append(const std::vector<double>& row) {
        if (row.size() != columns.size())
            throw tellin::error(fmt::format("series: a row of {} values for {} columns", row.size(), columns.size()));
        for (std::size_t c = 0; c < row.size(); ++c) data[c].push_back(row[c]);
    }
    [[nodiscard]] std::size_t rows() const { return data.empty() ? 0 : data[0].size(); }
    void truncate(std::size_t n) {
        for (auto& d : data) d.resize(std::min(n, d.size()));
    }
    [[nodiscard]] const std::vector<double>& column(const std::string& name) const {
        const auto it = std::find(columns.begin(), columns.end(), name);
        if (it == columns.end()) throw tellin::error(fmt::format("series has no column '{}'", name));
        return data[std::size_t(it - columns.begin())];
    }

    template <class Archive>
    void serialize(Archive& ar) {
        std::string names;
        for (const auto& c : columns) names += (names.empty() ? "" : ",") + c;
        std::string stored = names;
        ar.text("series_columns", stored);
        if (ar.loading() && stored != names)
            throw tellin::io_error(fmt::format("checkpoint series has columns [{}], this run writes [{}]", stored, names));
        for (std::size_t c = 0; c < columns.size(); ++c) ar.array("series/" + columns[c], data[c]);
        if (ar.loading())
            for (const auto& d : data)
                if (d.size() != rows()) throw tellin::io_error("checkpoint series columns have different lengths");
    }

    /// Digest of every column (names and values), for bit-identity checks.
    [[nodiscard]] std::string digest() const {
        tellin::io::digest d;
        for (std::size_t c = 0; c < columns.size(); ++c)
            d.text(columns[c]).number(std::uint64_t(data[c].size())).bytes(data[c].data(), data[c].size() * sizeof(double));
        return d.hex();
    }

    /// Write `path` whole (time_series layout, so readers are unchanged):
    /// to a temporary file, then renamed. The run's identity digest and its
    /// effective configuration (TOML, every option) are attributes of "/";
    /// `describe` adds what else the file should say (the case's /parameters).
    template <class Describe>
    void write(const std::string& path, const std::string& identity_digest, const std::string& config_toml,
               Describe&& describe) const {
        tellin::io::detail::atomic_output out(path);
        {
            tellin::io::time_series ts(out.temp_path(), columns, std::nullopt, std::max<std::size_t>(1, rows()),
                                       /*in_memory=*/true);
            std::vector<double> row(columns.size());
            for (std::size_t k = 0; k < rows(); ++k) {
                for (std::size_t c = 0; c < columns.size(); ++c) row[c] = data[c][k];
                ts.append(row);
            }
            ts.file().write_attribute("/", "run_identity", identity_digest);
            ts.file().write_attribute("/", "config", config_toml);
            describe(ts.file());
            ts.close();
        }
        out.commit(/*durable=*/true);
    }

    /// Why series.h5 is not this series ("" if it is): every column compared
    /// by digest, after the file's bytes are checked against their trailer.
    [[nodiscard]] std::string compare_file(const std::string& path) const {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) return "it is missing";
        try {
            (void)tellin::io::check_file_bytes(path, "series");
            auto f = tellin::io::hdf5_file::open(path, tellin::io::open_mode::read);
            series_store in(columns);
            for (std::size_t c = 0; c < columns.size(); ++c) {
                if (!f.exists(columns[c])) return fmt::format("it has no column {}", columns[c]);
                f.read(columns[c], in.data[c]);
            }
            if (in.rows() != rows()) return fmt::format("it has {} rows, the checkpoint {}", in.rows(), rows());
            if (in.digest() != digest())
                return fmt::format("its columns hash to {}, the checkpoint's to {}", in.digest(), digest());
        } catch (const tellin::error& e) {
            return fmt::format("it cannot be read ({})", e.what());
        }
        return "";
    }
};

}  // namespace scallop
