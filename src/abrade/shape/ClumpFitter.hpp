#pragma once
/// A clump of overlapping spheres fitted to a closed surface mesh, after Ferellec & McDowell
/// (2010); method, parameters and measured quality in docs/clump-generation.md.

#include "abrade/core/Types.hpp"
#include "abrade/shape/ClumpTemplate.hpp"
#include "abrade/shape/TriangleMesh.hpp"
#include "abrade/shape/UnionMassProperties.hpp"

#include <cstdint>

namespace abrade {

/// In which order mesh vertices are offered to grow a sphere.
enum class VertexOrder {
    /// Each step takes the vertex whose sphere adds the most estimated new volume: the cap of
    /// its sphere that lies beyond the clump's surface, taken as a plane at the vertex's
    /// distance from the clump. Deterministic; the default (docs/clump-generation.md compares
    /// it with Shuffled).
    GreatestGain,
    /// Ferellec & McDowell's order: the vertices shuffled (seeded), each taken in turn.
    Shuffled,
};

/// Parameters of fitClump. Lengths are fractions of the particle size, the diameter of the
/// sphere of the mesh's volume, d = (6 V / pi)^(1/3), so the defaults do not depend on scale.
struct ClumpFitOptions {
    /// Largest number of spheres (the paper uses about 200). Fitting stops earlier when every
    /// vertex is within skipDistance of the clump. At least 1.
    int targetSpheres = 200;
    /// r_min / d: a vertex whose sphere would be smaller is not used. In [0, 0.5).
    Real minRadius = 0.02;
    /// d_min / d: a vertex closer than this to the clump's surface (or inside it) gets no
    /// sphere. In [0, 0.5).
    Real skipDistance = 0.005;
    /// The mesh is refined (every triangle split into four) until it has at least
    /// verticesPerSphere x targetSpheres vertices, so that few-vertex meshes (a cube has 8)
    /// offer enough places for spheres. At least 1.
    int verticesPerSphere = 20;
    /// Whether every radius is then grown (or shrunk) by one common offset so that the
    /// clump's volume equals the mesh's (to voxel.relativeTolerance). Spheres inside a solid
    /// leave gaps at its edges and between their tangent points; the offset spreads the
    /// volume error over the whole surface as a small protrusion instead
    /// (docs/clump-generation.md). ClumpFitReport::radiusOffset reports it.
    bool matchVolume = true;
    /// Vertex order; see VertexOrder.
    VertexOrder order = VertexOrder::GreatestGain;
    /// Seed of the shuffle (VertexOrder::Shuffled only).
    std::uint64_t seed = 1;
    /// Accuracy of the clump's voxel mass properties (makeClumpTemplate).
    VoxelOptions voxel = {};
};

/// How well a fitted clump matches its mesh. Distances are relative to particleSize.
struct ClumpFitReport {
    /// Spheres in the clump.
    int sphereCount;
    /// Vertices of the refined mesh on which the fit ran (all of them enter the distances).
    int vertexCount;
    /// The diameter of the sphere of the mesh's volume, (6 V / pi)^(1/3), m.
    Real particleSize;
    /// Volume of the solid bounded by the mesh, m^3.
    Real meshVolume;
    /// Volume of the union of the spheres (voxel integration), m^3.
    Real clumpVolume;
    /// clumpVolume / meshVolume.
    Real volumeRatio;
    /// The clump's volume before the volume match, / meshVolume (= volumeRatio without it).
    Real unmatchedVolumeRatio;
    /// The common radius offset of the volume match, / particleSize (0 without it).
    Real radiusOffset;
    /// Mean over the refined mesh's vertices of their distance to the clump's surface, / d.
    /// Outside the clump this is exact; inside it is the depth below the surface of the
    /// deepest containing sphere, max_i (r_i - |P - c_i|), a lower bound.
    Real meanSurfaceDistance;
    /// The largest of those distances, / d.
    Real maxSurfaceDistance;
    /// Distance between the clump's and the mesh solid's centroids, / d.
    Real centroidOffset;
    /// Principal moments of the mesh solid per density, m^5, ascending.
    Vec3 meshPrincipalMoments;
    /// Principal moments of the clump per density, m^5, ascending.
    Vec3 clumpPrincipalMoments;
    /// Angle (rad) between the clump's and the mesh's principal axis of the same rank;
    /// NaN where the mesh's axis is not defined, its moment being within 1% of another.
    Vec3 axisAngles;
};

/// A fitted clump and its report.
struct ClumpFit {
    /// The clump's template and where its body frame sits in the mesh's frame.
    TemplateFit clump;
    /// Quality of the fit.
    ClumpFitReport report;
};

/// Fits a clump of spheres to `outwardMesh`, a closed surface oriented outwards (one returned
/// by checkClosedSolid). After refinement (verticesPerSphere), each vertex P with inward
/// normal n (area-weighted mean of its triangles') may carry the largest sphere tangent at P
/// that holds no vertex, centre P + r n, r = min over vertices B with PB.n > 0 of
/// |PB|^2 / (2 PB.n) (Ferellec & McDowell 2010), capped at half the distance along n to the
/// opposite side of the surface so that the centre stays inside. Vertices are taken in
/// `options.order`, skipping those within skipDistance of the clump or whose sphere is below
/// minRadius, until targetSpheres spheres; then the volume match (options.matchVolume).
/// Cost: O(C N) for N vertices and C = min(N, 20000) candidates (every k-th vertex beyond
/// that), plus O(targetSpheres (C + N + triangles)), plus a few voxel integrations of the
/// union (unionMassProperties). Deterministic. Throws InputError for options out of range,
/// when no vertex can carry a sphere, or from the voxel integration.
ClumpFit fitClump(const TriangleMesh& outwardMesh, const ClumpFitOptions& options = {});

} // namespace abrade
