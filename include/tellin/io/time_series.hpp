#pragma once
// Named double columns over time (energies, forces on a wall, ...) in one
// HDF5 file: one extendable, chunked 1-D dataset per column at the root (so
// h5py's f["E_kin"] is the whole column), the column order in the root
// attribute "columns". Column 0 is the time by convention ("t").
//
// Rows are buffered in memory and written by flush() (automatic every
// `buffer_rows` rows and at destruction). A run restarted from a checkpoint
// reopens the same file: with the same columns it appends, with other columns
// it refuses (io_error) rather than mixing two layouts. Rows written after the
// checkpoint by the run that died would otherwise appear twice; pass the
// checkpoint time as `resume_from_time` (or call truncate_after) to drop every
// row from the first one with t > resume time on.
//
// If a process dies during a flush the columns may end up with different
// lengths; reopening cuts them all to the shortest, so every kept row is
// whole.
#include <tellin/core/error.hpp>
#include <tellin/io/hdf5_file.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace tellin::io {

inline constexpr const char* time_series_format_name = "tellin-time-series";

class time_series {
public:
    /// Open `path`, creating it if it does not exist. An existing file must
    /// be a time series with exactly these columns (in this order). With
    /// `resume_from_time`, rows from the first one whose column 0 exceeds it
    /// are dropped (restart from a checkpoint at that time).
    /// `in_memory`: a new file is built in memory and written whole by
    /// close() (hdf5_file::create_in_memory), for a series written at once.
    time_series(const std::string& path, std::vector<std::string> columns,
                std::optional<double> resume_from_time = std::nullopt, std::size_t buffer_rows = 1024,
                bool in_memory = false)
        : columns_(std::move(columns)), buffer_rows_(std::max<std::size_t>(buffer_rows, 1)) {
        check_columns(path);
        std::error_code ec;
        if (std::filesystem::exists(path, ec))
            open_existing(path);
        else
            create_new(path, in_memory);
        buffer_.assign(columns_.size(), {});
        if (resume_from_time) truncate_after(*resume_from_time);
    }

    time_series(time_series&&) noexcept = default;
    time_series& operator=(time_series&& o) noexcept {
        if (this != &o) {
            close_quietly();
            file_ = std::move(o.file_);
            columns_ = std::move(o.columns_);
            datasets_ = std::move(o.datasets_);
            buffer_ = std::move(o.buffer_);
            stored_ = o.stored_;
            buffer_rows_ = o.buffer_rows_;
        }
        return *this;
    }
    time_series(const time_series&) = delete;
    time_series& operator=(const time_series&) = delete;

    /// Flushes; errors cannot be reported from a destructor, so call
    /// close() (or flush()) where losing the last rows matters.
    ~time_series() { close_quietly(); }

    /// Add one row; its size must equal the number of columns.
    void append(const std::vector<double>& row) {
        if (row.size() != columns_.size())
            fail("time series '{}': row of {} values appended, the file has {} columns", path(), row.size(),
                 columns_.size());
        for (std::size_t c = 0; c < row.size(); ++c) buffer_[c].push_back(row[c]);
        if (buffer_[0].size() >= buffer_rows_) flush();
    }

    /// Write buffered rows and flush the file to disk.
    void flush() {
        if (!file_.is_open()) return;
        const std::size_t k = buffer_.empty() ? 0 : buffer_[0].size();
        if (k > 0) {
            for (std::size_t c = 0; c < columns_.size(); ++c) write_rows(c, buffer_[c]);
            stored_ += k;
            for (auto& b : buffer_) b.clear();
        }
        file_.flush();
    }

    /// Drop every row from the first one whose time (column 0) is > t on.
    /// Rows at exactly t are kept: the checkpoint at t was written after them.
    void truncate_after(double t) {
        flush();
        std::vector<double> time;
        file_.read(columns_[0], time);
        const auto first_after = std::find_if(time.begin(), time.end(), [t](double x) { return x > t; });
        resize(std::size_t(first_after - time.begin()));
    }

    /// Flush and close, reporting errors.
    void close() {
        flush();
        datasets_.clear();
        file_.close();
    }

    /// All values of one column (stored and buffered).
    [[nodiscard]] std::vector<double> column(const std::string& name) const {
        const auto it = std::find(columns_.begin(), columns_.end(), name);
        if (it == columns_.end()) fail("time series '{}' has no column '{}'", path(), name);
        std::vector<double> v;
        file_.read(name, v);
        const auto& b = buffer_[std::size_t(it - columns_.begin())];
        v.insert(v.end(), b.begin(), b.end());
        return v;
    }

    [[nodiscard]] std::size_t rows() const { return stored_ + (buffer_.empty() ? 0 : buffer_[0].size()); }
    [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
    [[nodiscard]] const std::string& path() const { return file_.path(); }
    /// The file, for attributes of the caller's.
    [[nodiscard]] hdf5_file& file() { return file_; }

private:
    void check_columns(const std::string& path) const {
        if (columns_.empty()) fail("time series '{}': at least one column (the time) is needed", path);
        std::set<std::string> seen;
        for (const auto& c : columns_) {
            if (c.empty() || c == "." || c.find('/') != std::string::npos)
                fail("time series '{}': column name '{}' must be non-empty and contain no '/'", path, c);
            if (!seen.insert(c).second) fail("time series '{}': column '{}' appears twice", path, c);
        }
    }

    static std::string join(const std::vector<std::string>& v) {
        std::string s;
        for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + v[k];
        return s;
    }

    void create_new(const std::string& path, bool in_memory) {
        file_ = in_memory ? hdf5_file::create_in_memory(path) : hdf5_file::create(path);
        file_.write_attribute("/", "format", std::string(time_series_format_name));
        file_.write_string_list_attribute("/", "columns", columns_);
        // Extendable 1-D datasets must be chunked; 1024 doubles (8 KiB) per
        // chunk keeps both small and long series compact.
        const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 1024;
        h5_handle dcpl = h5_plist_handle(H5Pcreate(H5P_DATASET_CREATE));
        if (!dcpl || H5Pset_chunk(dcpl.get(), 1, &chunk) < 0) file_.fail("cannot set up chunked datasets");
        for (const auto& c : columns_) {
            h5_handle space = h5_dataspace_handle(H5Screate_simple(1, &zero, &unlimited));
            datasets_.push_back(file_.create_dataset(c, H5T_NATIVE_DOUBLE, space.get(), dcpl.get()));
        }
        file_.flush();
        stored_ = 0;
    }

    void open_existing(const std::string& path) {
        file_ = hdf5_file::open(path, open_mode::read_write);
        if (!file_.has_attribute("/", "format") ||
            file_.read_attribute<std::string>("/", "format") != time_series_format_name)
            throw io_error(fmt::format("'{}' exists but is not a tellin time series; not touching it", path));
        const auto stored = file_.read_string_list_attribute("/", "columns");
        if (stored != columns_)
            throw io_error(fmt::format("time series '{}' has columns [{}], this run writes [{}]: use another file",
                                       path, join(stored), join(columns_)));
        std::size_t n = std::size_t(-1), longest = 0;
        for (const auto& c : columns_) {
            h5_handle d = file_.open_dataset(c);
            file_.check_type<double>(d, c);
            const auto dims = file_.dataset_dims(d, c);
            if (dims.size() != 1) file_.fail(fmt::format("column '{}' is not 1-D", c));
            n = std::min<std::size_t>(n, dims[0]);
            longest = std::max<std::size_t>(longest, dims[0]);
            datasets_.push_back(std::move(d));
        }
        stored_ = longest;
        if (n != longest) resize(n);  // a flush was cut short: keep whole rows only
    }

    void resize(std::size_t n) {
        const hsize_t size = n;
        for (std::size_t c = 0; c < columns_.size(); ++c)
            if (H5Dset_extent(datasets_[c].get(), &size) < 0)
                file_.fail(fmt::format("cannot resize column '{}' to {} rows", columns_[c], n));
        stored_ = n;
        file_.flush();
    }

    void write_rows(std::size_t c, const std::vector<double>& v) {
        const hsize_t offset = stored_, count = v.size(), size = stored_ + v.size();
        const hid_t d = datasets_[c].get();
        if (H5Dset_extent(d, &size) < 0) file_.fail(fmt::format("cannot extend column '{}'", columns_[c]));
        h5_handle fspace = h5_dataspace_handle(H5Dget_space(d));
        h5_handle mspace = h5_dataspace_handle(H5Screate_simple(1, &count, nullptr));
        if (!fspace || !mspace ||
            H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, &offset, nullptr, &count, nullptr) < 0 ||
            H5Dwrite(d, H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT, v.data()) < 0)
            file_.fail(fmt::format("cannot append to column '{}'", columns_[c]));
    }

    void close_quietly() noexcept {
        try {
            if (file_.is_open()) close();
        } catch (...) {
            // Destructors must not throw; the rows of this flush are lost.
        }
    }

    hdf5_file file_;
    std::vector<std::string> columns_;
    std::vector<h5_handle> datasets_;
    std::vector<std::vector<double>> buffer_;  // per column, rows not yet written
    std::size_t stored_ = 0;                   // rows in the file
    std::size_t buffer_rows_ = 1024;
};

}  // namespace tellin::io
