#pragma once
/// Adaptive ray quadrature of the union volume a receding member sphere gives up
/// (docs/wear-geometry.md, "Counting the removed volume").

#include "abrade/core/Types.hpp"
#include "abrade/shape/Sphere.hpp"
#include "abrade/wear/RemovedRegion.hpp"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace abrade {

/// The spheres a member recedes through (physics.md §9): all pass through one fixed circle
/// (centre P = circleCentre, radius rho, in the plane normal to `axis`); the one at signed
/// offset delta from P along the axis has centre P + delta axis and radius
/// sqrt(delta^2 + rho^2). Offsets decrease as the member recedes, from startOffset (the
/// member as it is) to mergeOffset (the family's sphere that is the parent). A plain value.
struct RecessionFamily {
    /// Centre P of the circle the member shares with its parent, m (clump frame).
    Vec3 circleCentre;
    /// Unit vector from the parent's centre towards the member's centre.
    Vec3 axis;
    /// Radius rho of the circle, m (> 0).
    Real circleRadius;
    /// Offset of the member before recession: d - a, m.
    Real startOffset;
    /// Offset at which the family's sphere is the parent: -a, m (< startOffset).
    Real mergeOffset;

    /// Radius of the family's sphere at `offset`, m.
    Real radiusAt(Real offset) const;
    /// The family's sphere at `offset`.
    Sphere sphereAt(Real offset) const;
};

/// Distance from P, along a direction at cos(angle) = mu (>= 0) to the axis, to the
/// surface of the family's sphere at `offset`: delta mu + sqrt(delta^2 mu^2 + rho^2), in the
/// form that does not cancel when delta mu < 0. P lies inside every sphere of the family,
/// so the ray leaves each one exactly once.
Real familyExitDistance(Real mu, Real offset, Real rho);

/// The union volume given up when a member sphere moves through its RecessionFamily from
/// startOffset to an offset in [lowOffset, startOffset], with its moments. The removed
/// region lies, along each ray from P into the hemisphere on the member's side of the
/// circle, between the new and the old sphere's exits; radial integrals along a ray are
/// exact. The hemisphere of directions is cut into cells (a polar grid, then quadtree
/// splits), and each cell's part of the shell between the exits at lowOffset and
/// startOffset is tested against bounding spheres of the other members:
///  - inside one member: the cell contributes nothing;
///  - touching none: it contributes the whole shell, integrated in closed form in azimuth
///    and by 3-point Gauss in mu (the shell is axisymmetric);
///  - otherwise the cell is split, down to `depth` splits; a cell still touched there is
///    sampled by two rays at pseudo-random (hashed, deterministic) positions in its two
///    halves, each cut exactly by the members it touches.
/// The sampled cells carry all of the error; the difference of their two rays estimates
/// its variance, and refine() splits those with the largest error bounds. Occlusion does
/// not depend on the offset, so it is worked out once; each volume() call is then one pass
/// over the cells. Owns its tables; the inputs are copied from, not kept. build() may be
/// called again on the same object, which then reuses its buffers (no allocation once warm).
class ExposedShell {
public:
    /// The removed volume at an offset and its derivative.
    struct Estimate {
        /// Removed union volume, m^3 (>= 0, non-increasing in the offset).
        Real volume;
        /// d volume / d offset, m^2 (<= 0).
        Real slope;
    };

    /// Builds the tables for `family` and the other members of the clump (`occluders`,
    /// clump frame; those not overlapping the member are skipped) for offsets in
    /// [lowOffset, family.startOffset], lowOffset >= family.mergeOffset, with touched cells
    /// split `depth` >= 0 times below the polar grid. Replaces whatever was built before.
    void build(const RecessionFamily& family, std::span<const Sphere> occluders, Real lowOffset,
               int depth);

    /// Removed union volume when the member is moved to `offset` in [lowOffset,
    /// startOffset].
    Estimate volume(Real offset) const;
    /// Estimated variance of volume(offset).volume, m^6: the sum over the sampled cells of
    /// the squared difference of their two rays' estimates.
    Real variance(Real offset) const;
    /// Moments of the region removed when the member is moved to `offset` (clump frame).
    RemovedRegion region(Real offset) const;
    /// If the estimated variance at `offset` exceeds `targetVariance` (m^6), splits once
    /// sampled cells, split fewer than `maxDepth` times, largest error bound at `offset`
    /// first (LayerBound): as many as would bring the estimate to half the target if the
    /// variance were spread like the squared bounds and a split cut a cell's share
    /// eightfold. The choice uses the geometry only, never the rays, so the variance
    /// estimate of the cells kept stays unbiased. Does nothing once 40 000 cells are
    /// sampled. Returns the number of cells split (0: none needed or none can be).
    int refine(Real offset, Real targetVariance, int maxDepth);

private:
    /// A cell of directions: polar angle from thetaHigh to thetaLow (cos and sin of each),
    /// azimuth from phiBegin to phiEnd (cos and sin of each, span < pi), the number of
    /// splits that made it and an id for the sample hash.
    struct Cell {
        Real cosHigh, sinHigh, cosLow, sinLow;
        Real phiBegin, phiEnd;
        Real cosBegin, sinBegin, cosEnd, sinEnd;
        int depth;
        std::uint64_t id;
    };
    /// A cell that no member touches, integrated in closed form in azimuth and by three
    /// Gauss nodes in mu: node direction cosines and sines, the old exit and the weight
    /// (in mu) of each node, the azimuth span and the azimuthal integrals of cos, sin,
    /// cos^2, cos sin, sin^2.
    struct WholeCell {
        Real mu[3];
        Real sinTheta[3];
        Real tOld[3];
        Real muWeight[3];
        Real phiSpan;
        Real cosSum, sinSum, cos2Sum, cosSinSum, sin2Sum;
    };
    /// One sample ray of a touched cell: direction (mu, azimuth cos/sin), its weight (half
    /// the cell's solid angle) and its exposed segments in the tables.
    struct Sample {
        Real mu, cosPhi, sinPhi, weight;
        int begin, end;
    };
    /// A touched cell: its geometry, the members touching it (a range of m_lists) and
    /// its two samples (m_samples[sample], m_samples[sample + 1]).
    struct SampledCell {
        Cell cell;
        int listBegin, listEnd;
        int sample;
    };
    /// A member that may cover part of the shell, in the axis frame relative to P.
    struct Occluder {
        Vec3 centre;
        Real radius;
    };
    /// A sphere holding a cell's part of a shell, axis frame relative to P.
    struct Bound {
        Vec3 centre;
        Real radius;
    };
    /// How a member meets a Bound.
    enum class Contact { kMisses, kTouches, kContains };

    /// Bounds of a sampled cell's error when its layer removed at an offset is cut by a
    /// member (`cut`: the layer's volume over the cell) or not (`smooth`: the layer's
    /// change across the cell's span of mu, times its area); both 0 when covered. m^3.
    struct LayerBound {
        Real cut;
        Real smooth;
    };

    /// Cos and sin of a cell's middle polar angle and middle azimuth.
    struct MidAngles {
        Real cosTheta, sinTheta, cosPhi, sinPhi;
    };
    static MidAngles midAngles(const Cell& cell);
    /// The Bound of the shell over `cell` between the exits at innerOffset and
    /// startOffset.
    Bound bound(const Cell& cell, Real innerOffset) const;
    static Contact contact(const Occluder& o, const Bound& b);
    LayerBound layerBound(const SampledCell& cell, Real offset) const;
    /// Squared difference of the cell's two rays' estimates at `offset`, m^6.
    Real sampleVariance(const SampledCell& cell, Real offset) const;

    /// Classifies `cell` against the members m_lists[begin, end) and adds it as a whole or
    /// sampled cell, or splits it, while its depth is below depthLimit.
    void visit(const Cell& cell, std::size_t begin, std::size_t end, int depthLimit);
    /// Visits the four quarters of `cell`.
    void split(const Cell& cell, std::size_t begin, std::size_t end, int depthLimit);
    void addWholeCell(const Cell& cell);
    void addSampledCell(const Cell& cell, std::size_t begin, std::size_t end);
    /// Draws the two rays of `cell` into m_samples.
    void drawSamples(const SampledCell& cell);
    void addSample(Real mu, Real phi, Real weight, std::size_t begin, std::size_t end);
    /// Removed volume per steradian along each of a cell's two rays at `offset`, and the
    /// rays' contribution to the slope.
    void sampleRemoval(const SampledCell& cell, Real offset, Real removed[2], Real& slope) const;
    Vec3 direction(Real mu, Real cosPhi, Real sinPhi) const;

    RecessionFamily m_family{};
    Real m_lowOffset = 0.0;
    Vec3 m_e1;
    Vec3 m_e2;
    std::vector<Occluder> m_occluders;
    // Lists of occluder indices: first all of them, then each visited cell's (dropped
    // again when the cell turns out covered or whole).
    std::vector<int> m_lists;
    std::vector<WholeCell> m_whole;
    std::vector<SampledCell> m_sampled;
    // The sampled cells before a refine (kept for its capacity).
    std::vector<SampledCell> m_spare;
    std::vector<Sample> m_samples;
    // Exposed segments [lo, hi] of the sample rays, distances from P, m.
    std::vector<Real> m_lo;
    std::vector<Real> m_hi;
    // Scratch: the covered parts [lo, hi] of the ray being sampled.
    std::vector<std::pair<Real, Real>> m_covers;
};

} // namespace abrade
