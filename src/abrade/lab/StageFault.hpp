#pragma once
/// A numerical fault inside a stage of the triaxial sequence (a phase of sample preparation,
/// an isotropic stage, a shear test), holding the sample as the fault left it, so that the
/// command can write the diagnostic files next to the stage's output (docs/reliability.md).

#include "abrade/core/Error.hpp"
#include "abrade/lab/SamplePreparation.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <utility>

namespace abrade {

/// A NumericalFault with its stage named, the stage's output folder and the sample.
class StageFault : public NumericalFault {
public:
    /// `fault` with `stage` named in its message. `folder` is the stage's folder inside the
    /// output folder (kSampleFolder, the stage's or the test's name); `sample` is kept.
    StageFault(const NumericalFault& fault, const std::string& stage, std::string folder,
               PreparedSample sample);
    /// The stage's folder inside the output folder.
    const std::string& folder() const { return m_folder; }
    /// The sample when the fault was found (its simulation as the faulty step left it).
    PreparedSample& sample() const { return *m_sample; }

private:
    std::string m_folder;
    std::shared_ptr<PreparedSample> m_sample; ///< shared: an exception object is copied
};

/// Returns work(); a NumericalFault it throws becomes a StageFault naming `stage` and
/// `folder` that holds `sample` (moved from). A StageFault from an inner stage passes as is.
template <class Work>
decltype(auto) runStage(const std::string& stage, const std::string& folder, PreparedSample& sample,
                        Work&& work) {
    try {
        return work();
    } catch (const StageFault&) {
        throw;
    } catch (const NumericalFault& fault) {
        throw StageFault(fault, stage, folder, std::move(sample));
    }
}

/// Writes the diagnostic files of `fault` to OUT/<folder>/: fault.ckpt (a sample checkpoint,
/// which loadSampleCheckpoint reads) and the VTK frame fault-particles.vtu, fault-walls.vtu;
/// then throws the NumericalError whose message is the fault's and names the files.
[[noreturn]] void throwWithStageFaultFiles(const StageFault& fault,
                                           const std::filesystem::path& out);

} // namespace abrade
