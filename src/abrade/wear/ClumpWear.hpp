#pragma once
/// The paper's abrasive wear in a running simulation (paper §3, physics.md §9): Archard
/// volumes from the frictional work of each contact, gathered per sphere and realised in
/// batches by receding the spheres into their clumps (docs/wear.md).

#include "abrade/sim/Simulation.hpp"
#include "abrade/wear/SphereRecession.hpp"

#include <cstdint>
#include <vector>

namespace abrade {

class CheckpointWriter;
class CheckpointReader;

/// How wear is applied (SI units).
struct WearSettings {
    /// Archard coefficient k, m²/N: ΔV = k·μ·F_n·S per contact (paper Eq. 1–2). 0: no wear,
    /// at no cost.
    Real coefficient = 0;
    /// A sphere recedes once its pending volume reaches this fraction of its ball volume
    /// (4/3 π r³), in (0, 1] (docs/wear.md, "Batches").
    Real batchFraction = 0.001;
    /// Steps between two wear passes (each consumes the work done since the last), >= 1.
    int interval = 100;
    /// Every this many steps each body realises all its pending volume, however small, so
    /// that no sphere lags its wear for long, at a pass of its own (body id modulo the passes
    /// in the interval): realised at one step for all, the residuals of every sphere receded
    /// together and q/p′ of a paper-scale test dropped by up to 40% (docs/wear.md). 0: only
    /// flush() realises everything. >= 0, a multiple of interval.
    std::int64_t realiseInterval = 100000;
    /// Whether contacts with platens and membrane abrade the particle too (each gives the
    /// sphere its half of k·μ·F_n·S; the wall itself never wears). Off by default, as in the
    /// paper, where only particle–particle contacts abrade.
    bool abradeWalls = false;
    /// Accuracy controls of each recession event.
    RecessionOptions recession;
};

/// Running totals of the wear of a simulation, m³.
struct WearTotals {
    /// Σ ΔV asked for by Archard's law so far (all contacts).
    Real requested = 0;
    /// Union volume actually removed by recession events.
    Real removed = 0;
    /// Asked for but not yet realised (pending below the batch threshold).
    Real pending = 0;
    /// Asked for but impossible: wear of a body's last sphere beyond its centre.
    Real unrealised = 0;
    /// Recession events, and members that merged into their parents.
    std::int64_t events = 0;
    std::int64_t merges = 0;
};

/// Wear state of one simulation: what each sphere still owes, what each body has lost. Owns
/// nothing of the simulation; call afterStep() after every step of the simulation it was
/// made for (and only that one).
class ClumpWear {
public:
    /// Starts wear on `sim` as it is now: its masses are the initial ones, and frictional
    /// work done before now is discarded. Throws std::invalid_argument for settings out of
    /// range.
    ClumpWear(Simulation& sim, const WearSettings& settings);

    /// Whether wear is on (k > 0).
    bool active() const { return m_settings.coefficient > 0; }
    const WearSettings& settings() const { return m_settings; }

    /// Called after each step: gathers wall work when walls abrade, and every
    /// settings.interval steps runs a wear pass (consumes the contacts' frictional work,
    /// recedes the spheres whose pending volume passed the threshold — all of a body's once
    /// every settings.realiseInterval steps, at its own pass (realisesAt) —, reshapes their
    /// bodies).
    void afterStep(Simulation& sim);
    /// Runs a wear pass that realises every pending volume, whatever its size.
    void flush(Simulation& sim);

    /// The totals so far.
    WearTotals totals() const;
    /// Initial mass of all bodies together, kg.
    Real initialMass() const { return m_initialTotalMass; }
    /// Initial mass of body b, kg.
    Real initialMass(BodyId b) const { return m_initialMass[std::size_t(b)]; }
    /// Mass worn away from `sim` so far by Archard's law, % of the initial mass of all
    /// bodies: what the bodies have lost plus what is still pending.
    Real massLostPercent(const Simulation& sim) const;
    /// The pending part of it, %: worn by Archard's law, not yet taken from the geometry.
    Real pendingMassPercent(const Simulation& sim) const;
    /// Recession events of body b.
    std::int64_t events(BodyId b) const { return m_bodyEvents[std::size_t(b)]; }
    /// Union volume removed from each sphere's share of its clump so far, m³ (for VTK).
    const std::vector<Real>& wornVolume() const { return m_wornVolume; }

    /// Adds the wear state to `checkpoint` as section "lab.wear".
    void save(CheckpointWriter& checkpoint) const;
    /// Reads the state saved by save() for `sim` (settings come from the caller). Throws
    /// InputError naming the file if the section is missing, damaged or does not fit `sim`.
    static ClumpWear restore(const CheckpointReader& checkpoint, const Simulation& sim,
                             const WearSettings& settings);

private:
    /// The state of `sim` with no wear yet, without touching the simulation.
    ClumpWear(const Simulation& sim, const WearSettings& settings, int);
    /// One body's outcome of a wear pass.
    struct BodyChange;

    void wearPass(Simulation& sim, bool everything);
    /// Whether body `body` realises all its pending volume at the pass of step `step`.
    bool realisesAt(BodyId body, std::int64_t step) const;
    void gatherWallWork(const Simulation& sim);
    /// Realises the due pending volumes of one body (members in its current frame).
    BodyChange wearBody(const Simulation& sim, const SphereStore& spheres, BodyId body,
                        bool everything) const;
    bool isDue(Real pending, Real radius, bool everything) const;

    WearSettings m_settings;
    std::vector<Real> m_pending;       ///< per sphere, m³
    std::vector<Real> m_wornVolume;    ///< per sphere, m³
    std::vector<std::int32_t> m_mergedInto; ///< per sphere: the member it merged into, or −1
    std::vector<Real> m_initialMass;   ///< per body, kg
    std::vector<std::int64_t> m_bodyEvents;
    Real m_initialTotalMass = 0;
    WearTotals m_totals;
    std::vector<Real> m_work; ///< scratch: work per sphere of one pass, J
};

} // namespace abrade
