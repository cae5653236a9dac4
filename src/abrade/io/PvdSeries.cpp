#include "abrade/io/PvdSeries.hpp"

#include "abrade/io/AtomicFile.hpp"
#include "abrade/io/XmlEscape.hpp"

#include <cmath>
#include <fmt/format.h>
#include <iterator>
#include <stdexcept>

namespace abrade {

PvdSeries::PvdSeries(std::filesystem::path pvdPath) : m_path(std::move(pvdPath)) {
    rewrite();
}

void PvdSeries::addFrame(double time, const std::string& relativeFile, int part) {
    if (!std::isfinite(time) || relativeFile.empty()) {
        throw std::invalid_argument(
            fmt::format("'{}': frame needs a finite time and a file name, got time {} file '{}'",
                        m_path.string(), time, relativeFile));
    }
    m_frames.push_back({time, relativeFile, part});
    try {
        rewrite();
    } catch (...) {
        m_frames.pop_back();
        throw;
    }
}

void PvdSeries::rewrite() const {
    std::string text = "<?xml version=\"1.0\"?>\n"
                       "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" "
                       "header_type=\"UInt64\">\n"
                       "  <Collection>\n";
    auto out = std::back_inserter(text);
    for (const Frame& frame : m_frames) {
        // Shortest round-trip form: the time read back is the double that was written.
        fmt::format_to(out, "    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                       frame.time, frame.part, escapeXmlAttribute(frame.file));
    }
    text += "  </Collection>\n</VTKFile>\n";
    writeFileAtomically(m_path, text);
}

} // namespace abrade
