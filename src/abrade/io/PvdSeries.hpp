#pragma once
/// A ParaView collection (.pvd) that lists the frames of a run with their times.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace abrade {

/// The .pvd file of a series of VTK frames. The whole file is rewritten atomically at each
/// addFrame(), so it is valid at every moment of a run (ParaView can open it while the run
/// goes on, and a crash leaves the frames written so far). Rewriting costs O(frames) per call,
/// which is negligible next to writing the frame itself for the thousands of frames of a run.
class PvdSeries {
public:
    /// Writes an empty collection to `pvdPath` at once (replacing any earlier one), so a
    /// directory that cannot be written is reported before the run starts. Throws InputError.
    explicit PvdSeries(std::filesystem::path pvdPath);

    /// Adds the frame at `time` (s) stored in `relativeFile` (relative to the .pvd's
    /// directory, as ParaView resolves it); `part` distinguishes several files of one time
    /// (e.g. spheres and membrane). Throws InputError if the file cannot be rewritten (the
    /// frame is then not added), std::invalid_argument for a non-finite time or empty name.
    void addFrame(double time, const std::string& relativeFile, int part = 0);

    /// The .pvd file.
    const std::filesystem::path& path() const { return m_path; }
    /// Frames listed so far.
    std::size_t frameCount() const { return m_frames.size(); }

private:
    struct Frame {
        double time;
        std::string file;
        int part;
    };

    void rewrite() const;

    std::filesystem::path m_path;
    std::vector<Frame> m_frames;
};

} // namespace abrade
