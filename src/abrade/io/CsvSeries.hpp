#pragma once
/// A time series (one row per output interval) written to CSV while a run goes on.

#include "abrade/io/FdOutputBuffer.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace abrade {

/// Comma-separated series: a header line of column names, then one line per addRow().
/// The rows go to `<path>.partial`, handed to the OS at least every flushEveryRows() rows
/// so that a crash loses nothing already added; finish() syncs the file and renames it to
/// `path`, so a file without `.partial` is complete. Numbers are written in fmt's shortest
/// round-trip form (`{}`): reading them back gives the same doubles, and the same doubles
/// always give the same bytes. Errors of the file system throw InputError naming the file.
/// Movable (the file goes with it), not copyable.
class CsvSeries {
public:
    /// Creates `<path>.partial` and writes the header. `columns` must be non-empty names
    /// without ',', '"' or line breaks (std::invalid_argument otherwise).
    CsvSeries(std::filesystem::path path, std::vector<std::string> columns);
    /// Flushes what was added and leaves `<path>.partial` in place if finish() was not called:
    /// an interrupted run keeps its rows, marked as incomplete.
    ~CsvSeries();
    CsvSeries(CsvSeries&&) noexcept = default;
    CsvSeries& operator=(CsvSeries&&) = delete;
    CsvSeries(const CsvSeries&) = delete;
    CsvSeries& operator=(const CsvSeries&) = delete;

    /// Appends one row; `values.size()` must equal the column count (std::invalid_argument).
    void addRow(std::span<const double> values);
    /// Rows between two hand-overs to the OS (>= 1, std::invalid_argument otherwise).
    void setFlushEveryRows(std::size_t rows);
    /// Rows between two hand-overs to the OS; 1 unless set.
    std::size_t flushEveryRows() const { return m_flushEveryRows; }
    /// Syncs the rows to the disk and renames `<path>.partial` to `path`. No row can be added
    /// afterwards (std::logic_error).
    void finish();

    /// The final file name.
    const std::filesystem::path& path() const { return m_path; }
    /// The file written until finish().
    const std::filesystem::path& partialPath() const { return m_partialPath; }
    /// Column names, in order.
    const std::vector<std::string>& columns() const { return m_columns; }
    /// Rows added so far.
    std::size_t rowCount() const { return m_rowCount; }

private:
    void requireOpen() const;

    std::filesystem::path m_path;
    std::filesystem::path m_partialPath;
    std::vector<std::string> m_columns;
    std::size_t m_flushEveryRows = 1;
    std::size_t m_rowsSinceFlush = 0;
    std::size_t m_rowCount = 0;
    // Held by pointer so that the series can move; null once finished or moved from.
    std::unique_ptr<FdOutputBuffer> m_file;
    std::string m_line;
};

} // namespace abrade
