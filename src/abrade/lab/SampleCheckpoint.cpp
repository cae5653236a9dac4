#include "abrade/lab/SampleCheckpoint.hpp"

#include "abrade/io/CheckpointReader.hpp"
#include "abrade/io/CheckpointWriter.hpp"

#include <fmt/format.h>

namespace abrade {

namespace {

constexpr std::string_view kCellSection = "lab.cell";

} // namespace

CheckpointWriter sampleCheckpoint(const Simulation& sim, const TriaxialCell& cell) {
    CheckpointWriter writer;
    sim.save(writer);
    CheckpointSectionWriter& s = writer.section(kCellSection);
    s.write(cell.bottom);
    s.write(cell.top);
    s.write(cell.membrane);
    s.write(cell.around);
    s.write(cell.rows);
    s.write(cell.radius);
    return writer;
}

void saveSampleCheckpoint(const std::filesystem::path& path, const Simulation& sim,
                          const TriaxialCell& cell) {
    sampleCheckpoint(sim, cell).write(path);
}

PreparedSample loadSampleCheckpoint(const std::filesystem::path& path, int threads) {
    const CheckpointReader reader(path);
    PreparedSample sample;
    sample.sim = std::make_unique<Simulation>(Simulation::restore(reader, threads));
    CheckpointSectionReader s = reader.section(kCellSection);
    TriaxialCell& cell = sample.cell;
    s.read(cell.bottom);
    s.read(cell.top);
    s.read(cell.membrane);
    s.read(cell.around);
    s.read(cell.rows);
    s.read(cell.radius);
    s.finish();
    const Simulation& sim = *sample.sim;
    const auto planes = PlaneId(sim.planes().size());
    const bool fits = cell.bottom >= 0 && cell.bottom < planes && cell.top >= 0 &&
                      cell.top < planes && cell.membrane >= 0 &&
                      std::size_t(cell.membrane) < sim.meshes().size() && cell.around > 2 &&
                      cell.rows > 0 && cell.radius > 0 &&
                      std::size_t(cell.around) * std::size_t(cell.rows + 1) ==
                          sim.meshVertices(cell.membrane).size();
    if (!fits)
        s.fail("the cell (platen ids, membrane ring layout, radius) does not fit the saved "
               "simulation");
    return sample;
}

} // namespace abrade
