#include "abrade/io/CsvSeries.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/AtomicFile.hpp"

#include <fmt/format.h>
#include <iterator>
#include <stdexcept>

namespace abrade {
namespace {

std::filesystem::path partialPathFor(const std::filesystem::path& path) {
    std::filesystem::path partial = path;
    partial += ".partial";
    return partial;
}

void checkColumnName(const std::string& name) {
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
        throw std::invalid_argument(
            fmt::format("CSV column name '{}': expected a non-empty name without ',', '\"' or "
                        "line breaks",
                        name));
    }
}

} // namespace

CsvSeries::CsvSeries(std::filesystem::path path, std::vector<std::string> columns)
    : m_path(std::move(path)), m_partialPath(partialPathFor(m_path)),
      m_columns(std::move(columns)) {
    if (m_columns.empty()) {
        throw std::invalid_argument(
            fmt::format("CSV series '{}': expected at least one column", m_path.string()));
    }
    for (const std::string& name : m_columns)
        checkColumnName(name);
    m_file = std::make_unique<FdOutputBuffer>(m_partialPath);
    m_file->write(fmt::format("{}\n", fmt::join(m_columns, ",")));
    m_file->flushToOs();
}

CsvSeries::~CsvSeries() {
    if (!m_file) return;
    // A destructor must not throw; the rows already handed over are on the OS side anyway.
    try {
        m_file->flushToOs();
    } catch (const InputError&) {
    }
}

void CsvSeries::addRow(std::span<const double> values) {
    requireOpen();
    if (values.size() != m_columns.size()) {
        throw std::invalid_argument(fmt::format("CSV series '{}': row of {} values, expected {}",
                                                m_path.string(), values.size(), m_columns.size()));
    }
    m_line.clear();
    auto out = std::back_inserter(m_line);
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (i > 0) m_line.push_back(',');
        fmt::format_to(out, "{}", values[i]);
    }
    m_line.push_back('\n');
    m_file->write(m_line);
    ++m_rowCount;
    if (++m_rowsSinceFlush >= m_flushEveryRows) {
        m_file->flushToOs();
        m_rowsSinceFlush = 0;
    }
}

void CsvSeries::setFlushEveryRows(std::size_t rows) {
    if (rows == 0) {
        throw std::invalid_argument(
            fmt::format("CSV series '{}': flushEveryRows must be >= 1", m_path.string()));
    }
    m_flushEveryRows = rows;
}

void CsvSeries::finish() {
    requireOpen();
    m_file->syncToDisk();
    m_file->close();
    m_file.reset();
    renameDurably(m_partialPath, m_path);
}

void CsvSeries::requireOpen() const {
    if (!m_file) {
        throw std::logic_error(
            fmt::format("CSV series '{}' is finished or moved from", m_path.string()));
    }
}

} // namespace abrade
