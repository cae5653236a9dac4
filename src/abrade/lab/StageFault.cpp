#include "abrade/lab/StageFault.hpp"

#include "abrade/io/FaultFiles.hpp"
#include "abrade/lab/SampleCheckpoint.hpp"
#include "abrade/lab/TriaxialSequence.hpp"

namespace abrade {

StageFault::StageFault(const NumericalFault& fault, const std::string& stage, std::string folder,
                       PreparedSample sample)
    : NumericalFault(fault.inStage(stage)), m_folder(std::move(folder)),
      m_sample(std::make_shared<PreparedSample>(std::move(sample))) {}

void throwWithStageFaultFiles(const StageFault& fault, const std::filesystem::path& out) {
    Simulation& sim = *fault.sample().sim;
    const TriaxialCell& cell = fault.sample().cell;
    throwWithFaultFiles(fault, out / fault.folder(), sampleCheckpoint(sim, cell), sim,
                        cellWallView(sim, cell));
}

} // namespace abrade
