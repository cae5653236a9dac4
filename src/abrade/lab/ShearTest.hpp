#pragma once
/// A triaxial shear test from an isotropic state: stress-controlled at first (the deviator
/// raised at a set rate to a set q/p′), then strain-controlled (the top platen at a constant
/// axial strain rate) to the final axial strain; the membrane holds the confining pressure
/// throughout. Measurements every Δε_a as physics.md §7 defines them.

#include "abrade/config/TriaxialExperiment.hpp"
#include "abrade/lab/CellServo.hpp"
#include "abrade/lab/SamplePreparation.hpp"
#include "abrade/wear/ClumpWear.hpp"

#include <functional>
#include <string>
#include <vector>

namespace abrade {

/// One measurement (SI units, strains as fractions, compression positive).
struct ShearMeasurement {
    Real axialStrain = 0;      ///< ε_a = (h0 − h)/h0
    Real volumetricStrain = 0; ///< ε_v = (V0 − V)/V0, contraction positive
    Real sigma1 = 0;           ///< mean axial stress of the two platens, Pa
    Real sigma3 = 0;           ///< confining pressure, Pa
    Real q = 0;                ///< σ1 − σ3, Pa
    Real p = 0;                ///< (σ1 + 2σ3)/3, Pa
    Real stressRatio = 0;      ///< q/p
    Real sinPhiMobilised = 0;  ///< (σ1 − σ3)/(σ1 + σ3)
    Real coordination = 0;     ///< ParticleContacts::coordination
    Real kineticEnergy = 0;    ///< J
    Real inertialNumber = 0;   ///< ε̇ d √(ρ/p)
    /// Mass worn away since the test began by Archard's law, % of the sample's initial mass
    /// (0 without abrasion; the part still pending in batches included: massPendingPercent).
    Real massLostPercent = 0;
    Real membraneStress = 0; ///< the membrane's measured mean stress, Pa
    Real time = 0;           ///< simulated time since the test began, s
    /// Mass worn away since the sample was made (isotropic stages included), %.
    Real massLostTotalPercent = 0;
    /// Of it, the part not yet taken from the particles' geometry (docs/wear.md), %.
    Real massPendingPercent = 0;
    /// ParticleContacts::spherePairsPerContact: how many member pairs carry a contact.
    Real spherePairsPerContact = 0;
    /// Energy the local damping has taken out of the particles since the test began, J.
    Real dampingWork = 0;
    /// Work the platens and the membrane have done on the particles since the test began, J
    /// (TriaxialCell's boundaryPower over the steps).
    Real boundaryWork = 0;
};

/// The columns of a test's series.csv, in ShearMeasurement's order.
std::vector<std::string> shearColumns();
/// A measurement as a CSV row in shearColumns() order.
std::vector<double> shearRow(const ShearMeasurement& m);

/// Receives each measurement as it is made.
using MeasurementSink = std::function<void(const ShearMeasurement&)>;
/// Asked to write VTK frame number `index` (0, 1, ...) of the running test.
using FrameSink = std::function<void(int index)>;

/// Where a running shear test is: everything its loop carries from step to step besides the
/// simulation, the cell and the wear, so that a test saved in a checkpoint continues bit for
/// bit (lab/SampleCheckpoint.hpp). A fresh value starts a test.
struct ShearTestState {
    /// The part being run: 0 not started, 1 stress-controlled, 2 strain-controlled, 3 done.
    std::int32_t part = 0;
    /// The sample at the start: height between the platens (m), enclosed volume (m³),
    /// simulated time (s), mean volume-equivalent diameter (m), mass lost before (%).
    Real initialHeight = 0, initialVolume = 0, startTime = 0, meanDiameter = 0, lostAtStart = 0;
    /// Simulated time the stress-controlled part began, s.
    Real stressStart = 0;
    /// Axial strain of the next row and of the next frame.
    Real nextOutput = 0, nextFrame = 0;
    /// Axial strain and time of the last row (the strain rate of the inertial number).
    Real lastStrain = 0, lastTime = 0;
    /// Frames written.
    std::int32_t frames = 0;
    /// The rows so far, shearRow() after shearRow().
    std::vector<double> rows;
};

/// Where the results of a shear test go.
struct ShearTestOutputs {
    /// Every measurement row.
    MeasurementSink measure;
    /// Progress lines for the user (about every 5 s of wall time).
    ProgressSink progress;
    /// Called every frameInterval of axial strain from the start (when both are set).
    FrameSink frame;
    /// Axial strain between two frames (fraction); 0: no frames.
    Real frameInterval = 0;
    /// Called with the test's state at the first row after every checkpointInterval steps of
    /// the simulation (just after a row, the work columns' sums since the last row are zero,
    /// so the rows hold all of the test's state).
    std::function<void(const ShearTestState&)> checkpoint;
    /// Steps between two checkpoint calls (at least); 0: none.
    std::int64_t checkpointInterval = 0;
};

/// Runs `test` on the sample in `cell` at confining pressure `pressure` (Pa), `wear`
/// abrading the particles: a measurement at the start and then every test.outputInterval of
/// axial strain, and one at the end (after the wear still pending has been realised). Starts
/// from `state` (a fresh value: from the beginning; a saved one: where it was saved, the
/// measurements already made are not repeated) and leaves it done. NumericalError if the
/// stress-controlled part does not reach its ratio within 10 s of simulated time.
void runShearTest(Simulation& sim, const TriaxialCell& cell, const ShearTestConfig& test,
                  Real pressure, const ServoSettings& servo, ClumpWear& wear,
                  ShearTestState& state, const ShearTestOutputs& outputs);

} // namespace abrade
