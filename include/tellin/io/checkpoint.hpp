#pragma once
// Checkpoints: the complete dynamic state of a scene in one HDF5 file, for
// bit-identical restarts.
//
// The scene describes its own state through serialize(Archive&); this header
// provides the two archives (HDF5 writer and reader) and the file protocol:
//
//   /                  attributes: format = "tellin-checkpoint",
//                      format_version, scene (caller's tag),
//                      checksum = "xxh3-64:<hex>", complete = 1
//   /time, /step, ...  scalar datasets   (ar.value(name, v))
//   /particles/..., /list/..., /walls/<w>/...   arrays (ar.array(name, v))
//   /text              string attributes (ar.text(name, s)): run records
//
// Besides the scene, a checkpoint may carry any number of "parts" (objects
// with serialize(Archive&), e.g. a scenario's run record and its time
// series), written after the scene and read back by the same call.
//
// Protocol, so that a crash never costs the last good checkpoint:
//   - the file is written as `path.tmp` and renamed over `path` only when
//     complete (fsync'ed before and after the rename);
//   - the root attribute `complete` is written last, after all state: a file
//     without it is refused even if it somehow got the final name;
//   - `scene` holds a caller-chosen tag (e.g. the scenario name) so that a
//     run refuses a checkpoint written by another scene type;
//   - `checksum` is the digest of every dataset and attribute (io/digest.hpp),
//     computed from the written file before `complete` is set and verified
//     before anything is read: a changed number anywhere is refused.
//
// Values keep their exact C++ type in the file (float64, uint64, int32, int8,
// bool as uint8) and reads check the type strictly, so a restart reproduces
// the original run bit for bit.
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>
#include <tellin/io/digest.hpp>
#include <tellin/io/hdf5_file.hpp>
#include <tellin/io/parameters_io.hpp>
#include <tellin/scene/id_keyed_state.hpp>

#include <fmt/core.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace tellin::io {

inline constexpr const char* checkpoint_format_name = "tellin-checkpoint";
/// Bump when the layout changes incompatibly; readers refuse newer files.
/// Version 2 added the checksum (version 1 files load unverified).
inline constexpr int checkpoint_format_version = 2;

namespace detail {
template <class T>
inline constexpr bool checkpoint_scalar_v = std::is_same_v<T, double> || std::is_same_v<T, bool> ||
                                            (std::is_integral_v<T> && (sizeof(T) == 4 || sizeof(T) == 8));
template <class T>
inline constexpr bool checkpoint_element_v =
    std::is_same_v<T, double> || std::is_same_v<T, vec3> || std::is_same_v<T, index_t> ||
    std::is_same_v<T, particle_id> || std::is_same_v<T, std::int8_t>;
}  // namespace detail

/// Archive that writes a scene's state (Scene::serialize with loading() == false).
class checkpoint_writer {
public:
    /// Create `path` (truncating it) and write the format header. The file is
    /// built in memory and written by finish() (hdf5_file::create_in_memory).
    explicit checkpoint_writer(const std::string& path, const std::string& scene_tag = "")
        : file_(hdf5_file::create_in_memory(path)) {
        file_.write_attribute("/", "format", std::string(checkpoint_format_name));
        file_.write_attribute("/", "format_version", checkpoint_format_version);
        file_.write_attribute("/", "scene", scene_tag);
    }

    [[nodiscard]] bool loading() const { return false; }

    template <class T>
    void value(const std::string& name, T& v) {
        static_assert(detail::checkpoint_scalar_v<T>, "checkpoint value: double, bool or a 32/64-bit integer");
        file_.write_scalar(name, v);
    }

    template <class T>
    void array(const std::string& name, std::vector<T>& v) {
        static_assert(detail::checkpoint_element_v<T>,
                      "checkpoint array: double, vec3, index_t, particle_id or std::int8_t elements");
        file_.write(name, v);
    }

    /// A short string (stored as an attribute of /text).
    void text(const std::string& name, std::string& v) {
        file_.require_group("text");
        file_.write_attribute("text", name, v);
    }

    /// Store the checksum of everything written, mark the file complete
    /// (last write) and close it, reporting errors.
    void finish() {
        file_.flush();
        file_.write_attribute("/", "checksum", content_digest(file_, {"checksum", "complete"}));
        file_.write_attribute("/", "complete", std::uint8_t(1));
        file_.close();
    }

    [[nodiscard]] hdf5_file& file() { return file_; }

private:
    hdf5_file file_;
};

/// Archive that reads a scene's state (Scene::serialize with loading() == true).
/// The constructor validates the header; vectors are resized to the stored
/// sizes; a missing dataset is an io_error naming it and the file.
class checkpoint_reader {
public:
    explicit checkpoint_reader(const std::string& path, const std::string& expect_tag = "") : path_(path) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) throw io_error(fmt::format("checkpoint '{}' does not exist", path));
        // Its bytes against their trailer first (io/file_bytes.hpp): HDF5 may
        // crash walking a damaged structure before the checksum below is reached.
        bytes_ = check_file_bytes(path, "checkpoint");
        std::string why;
        file_ = hdf5_file::try_open(path, open_mode::read, &why);
        if (!file_.is_open())
            throw io_error(
                fmt::format("checkpoint '{}' cannot be read: truncated, corrupt, unreadable or not an "
                            "HDF5 file (HDF5: {})",
                            path, why));
        if (!file_.has_attribute("/", "format") ||
            file_.read_attribute<std::string>("/", "format") != checkpoint_format_name)
            throw io_error(fmt::format("'{}' is an HDF5 file but not a tellin checkpoint (no format = '{}' attribute)",
                                       path, checkpoint_format_name));
        version_ = file_.read_attribute<int>("/", "format_version");
        if (version_ < 1 || version_ > checkpoint_format_version)
            throw io_error(fmt::format("checkpoint '{}' has format version {}; this build reads versions 1 to {}", path,
                                       version_, checkpoint_format_version));
        if (!file_.has_attribute("/", "complete"))
            throw io_error(
                fmt::format("checkpoint '{}' is incomplete (no 'complete' marker: its writer stopped "
                            "before finishing)",
                            path));
        if (version_ >= 2) {
            if (!file_.has_attribute("/", "checksum"))
                throw io_error(fmt::format("checkpoint '{}' has no checksum attribute (format version {} requires one)",
                                           path, version_));
            const auto stored = file_.read_attribute<std::string>("/", "checksum");
            const auto actual = content_digest(file_, {"checksum", "complete"});
            if (stored != actual)
                throw io_error(
                    fmt::format("checkpoint '{}' is corrupt: its contents hash to {}, its checksum says {} "
                                "(a changed or damaged byte; the file is left as it is)",
                                path, actual, stored));
        }
        tag_ = file_.read_attribute<std::string>("/", "scene");
        if (!expect_tag.empty() && tag_ != expect_tag)
            throw io_error(fmt::format("checkpoint '{}' was written by scene '{}', this run expects scene '{}'", path,
                                       tag_, expect_tag));
    }

    [[nodiscard]] bool loading() const { return true; }

    template <class T>
    void value(const std::string& name, T& v) {
        static_assert(detail::checkpoint_scalar_v<T>, "checkpoint value: double, bool or a 32/64-bit integer");
        v = file_.read_scalar<T>(name);
    }

    template <class T>
    void array(const std::string& name, std::vector<T>& v) {
        static_assert(detail::checkpoint_element_v<T>,
                      "checkpoint array: double, vec3, index_t, particle_id or std::int8_t elements");
        file_.read(name, v);
    }

    void text(const std::string& name, std::string& v) {
        if (!has_text(name)) throw io_error(fmt::format("checkpoint '{}' has no text entry '{}'", path_, name));
        v = file_.read_attribute<std::string>("text", name);
    }
    [[nodiscard]] bool has_text(const std::string& name) const {
        return file_.exists("text") && file_.has_attribute("text", name);
    }

    [[nodiscard]] const std::string& path() const { return path_; }
    [[nodiscard]] const std::string& scene_tag() const { return tag_; }
    [[nodiscard]] int format_version() const { return version_; }
    /// Whether the file's bytes were verified against a byte trailer (false:
    /// a file written before trailers, verified by its contents' checksum alone).
    [[nodiscard]] bool bytes_verified() const { return bytes_.has_trailer; }
    [[nodiscard]] const hdf5_file& file() const { return file_; }

private:
    std::string path_;
    hdf5_file file_;
    std::string tag_;
    int version_ = 0;
    file_bytes bytes_;
};

/// An archive that hashes what a writer would store (names, types, values),
/// for a digest of a scene's whole dynamic state: positions, velocities,
/// spins, contact histories, lists, walls and bodies. Two runs have the same
/// state_digest exactly when their checkpoints would hold the same numbers.
class digest_archive {
public:
    [[nodiscard]] bool loading() const { return false; }
    template <class T>
    void value(const std::string& name, T& v) {
        static_assert(detail::checkpoint_scalar_v<T>, "checkpoint value: double, bool or a 32/64-bit integer");
        d_.text(name).number(v);
    }
    template <class T>
    void array(const std::string& name, std::vector<T>& v) {
        static_assert(detail::checkpoint_element_v<T>,
                      "checkpoint array: double, vec3, index_t, particle_id or std::int8_t elements");
        d_.text(name).number(std::uint64_t(v.size())).bytes(v.data(), v.size() * sizeof(T));
    }
    void text(const std::string& name, std::string& v) { d_.text(name).text(v); }
    [[nodiscard]] std::string hex() const { return d_.hex(); }

private:
    digest d_;
};

/// The digest of a scene's dynamic state (see digest_archive).
template <class Scene>
std::string state_digest(Scene& s) {
    digest_archive a;
    s.serialize(a);
    return a.hex();
}

/// The digest of a scene's state keyed by ids (scene/id_keyed_state.hpp):
/// the same for any process count and store order. Collective when the
/// scene is split; the first process's is the whole state's, the others'
/// an empty string.
template <class Scene>
std::string state_digest_by_id(Scene& s) {
    auto st = s.state_by_id();
    if (!st.whole) return {};
    digest_archive a;
    st.serialize(a);
    return a.hex();
}

namespace detail {
// The file of write_checkpoint(_by_id): the state (save(writer)), then the
// parts, then what made the state (not read back: the scene is configured;
// after the parts, so that where a part records a configuration's value of
// the same key, io::parameters_part, the scene's own value is the one kept),
// written atomically and synced.
template <class Scene, class SaveState, class... Parts>
void write_checkpoint_file(Scene& s, const std::string& path, const std::string& scene_tag, SaveState&& save,
                           Parts&... parts) {
    atomic_output out(path);
    {
        checkpoint_writer w(out.temp_path(), scene_tag);
        save(w);
        (parts.serialize(w), ...);
        write_scene_parameters(w.file(), s);
        w.finish();
    }
    out.commit(/*durable=*/true);
}

// load(), its errors named with the checkpoint's path: the reader's messages
// name the file; the scene's own checks ("checkpoint has 5 walls, the scene
// 6") and std::logic_error (e.g. std::out_of_range from a record of the
// wrong length) do not.
template <class Load>
void load_naming_path(const std::string& path, Load&& load) {
    try {
        load();
    } catch (const io_error& e) {
        const std::string m = e.what();
        if (m.find(path) != std::string::npos) throw;
        throw io_error(fmt::format("checkpoint '{}': {}", path, m));
    } catch (const std::logic_error& e) {
        throw io_error(fmt::format("checkpoint '{}' does not match this scene: {}", path, e.what()));
    }
}
}  // namespace detail

/// Write the state of `s` to `path`, atomically: `path.tmp` is written,
/// synced and renamed over `path`; on any failure `path` is untouched and
/// the temporary file removed. `scene_tag` is stored for read_checkpoint's
/// expect_tag check. (Scene::serialize is non-const; saving does not change
/// the state.)
/// Each of `parts` (serialize(Archive&)) is written after the scene.
template <class Scene, class... Parts>
void write_checkpoint(Scene& s, const std::string& path, const std::string& scene_tag = "", Parts&... parts) {
    detail::write_checkpoint_file(
        s, path, scene_tag, [&](checkpoint_writer& w) { s.serialize(w); }, parts...);
}

/// Write the state of `s` keyed by ids (scene/id_keyed_state.hpp) to `path`,
/// atomically, as write_checkpoint. Split across processes it is collective:
/// the state is gathered onto the first process, which alone writes. Any
/// process count takes it up: read_checkpoint_by_id, then (split)
/// distribute, then resume().
template <class Scene, class... Parts>
void write_checkpoint_by_id(Scene& s, const std::string& path, const std::string& scene_tag = "", Parts&... parts) {
    auto st = s.state_by_id();
    if (st.whole)
        detail::write_checkpoint_file(
            s, path, scene_tag, [&](checkpoint_writer& w) { st.serialize(w); }, parts...);
}

/// Whether a checkpoint holds the state keyed by ids (write_checkpoint_by_id)
/// rather than with the lists (write_checkpoint).
[[nodiscard]] inline bool holds_state_by_id(checkpoint_reader& r) {
    if (!r.has_text("layout")) return false;
    std::string layout;
    r.text("layout", layout);
    return layout == "by_id";
}

/// Replace the state of `s` by the id-keyed checkpoint of `r` (every
/// particle; each of `parts` is read after the state); then distribute (if
/// split) and s.resume(). Errors as read_checkpoint's; `s` is unchanged on one.
template <class Scene, class... Parts>
void read_checkpoint_by_id(Scene& s, checkpoint_reader& r, Parts&... parts) {
    id_keyed_state<Scene> st;
    detail::load_naming_path(r.path(), [&] {
        st.serialize(r);
        (parts.serialize(r), ...);
    });
    s.restore_by_id(std::move(st));
}

/// Replace the state of `s` by the checkpoint at `path`. `s` must be
/// configured like the scene that wrote it (same types, walls, bodies, law
/// parameters, config); its particles are replaced. Throws io_error naming
/// the path and the reason if the file is missing, unreadable, truncated, not
/// a checkpoint, incomplete, of another scene tag (when `expect_tag` is not
/// empty) or inconsistent with the scene. When Scene is copyable the load is
/// all-or-nothing: on failure `s` is unchanged.
template <class Scene, class... Parts>
void read_checkpoint(Scene& s, checkpoint_reader& r, Parts&... parts) {
    const std::string& path = r.path();
    if (holds_state_by_id(r))
        throw io_error(
            fmt::format("checkpoint '{}' holds the state keyed by ids: read it with read_checkpoint_by_id "
                        "(then resume())",
                        path));
    auto load = [&](Scene& target) {
        detail::load_naming_path(path, [&] {
            target.serialize(r);
            (parts.serialize(r), ...);
        });
    };
    if constexpr (std::is_copy_constructible_v<Scene> && std::is_move_assignable_v<Scene>) {
        Scene loaded = s;
        load(loaded);
        s = std::move(loaded);
    } else {
        load(s);
    }
}

/// As above, opening (and verifying) `path` first; each of `parts` is read
/// after the scene.
template <class Scene, class... Parts>
void read_checkpoint(Scene& s, const std::string& path, const std::string& expect_tag = "", Parts&... parts) {
    checkpoint_reader r(path, expect_tag);
    read_checkpoint(s, r, parts...);
}

}  // namespace tellin::io
