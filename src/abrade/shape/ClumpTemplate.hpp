#pragma once
/// The rigid shape of a clump of spheres in its principal body frame.

#include "abrade/core/Types.hpp"
#include "abrade/shape/Sphere.hpp"
#include "abrade/shape/UnionMassProperties.hpp"

#include <span>
#include <vector>

namespace abrade {

/// A rigid clump shape in its body frame: origin at the centroid, axes = principal axes.
/// A value type; whoever places clumps (a sample, a generator) owns the templates.
struct ClumpTemplate {
    /// Member spheres, body frame, m.
    std::vector<Sphere> spheres;
    /// Volume of the union, m^3.
    Real volume;
    /// Principal moments of inertia divided by density, m^5, ascending, about the body axes.
    Vec3 principalMomentsPerDensity;
    /// Radius of the smallest origin-centred sphere holding every member: max |centre| + radius, m.
    Real boundingRadius;
    /// Smallest member radius, m.
    Real minRadius;
    /// Largest member radius, m.
    Real maxRadius;
};

/// A clump template together with where its body frame sits in the frame of the input
/// spheres: input point = centroid + bodyToInput * body point.
struct TemplateFit {
    /// The shape in its body frame.
    ClumpTemplate shape;
    /// Centroid of the union in the input frame, m.
    Vec3 centroid;
    /// Rotation from the body frame to the input frame (unit quaternion).
    Quat bodyToInput;
};

/// Builds the template of the union of `spheresInAnyFrame` (m): mass properties by
/// unionMassProperties (density 1), then the members re-expressed in the principal frame.
/// A clump built from world-space spheres is then placed at X = centroid with
/// orientation q = bodyToInput, member i at X + q * shape.spheres[i].centre.
/// Throws InputError as unionMassProperties does.
TemplateFit makeClumpTemplate(std::span<const Sphere> spheresInAnyFrame,
                              const VoxelOptions& options = {});

/// The template scaled by s > 0 (lengths x s, volume x s^3, inertia x s^5).
/// Throws InputError if s is not positive and finite.
ClumpTemplate scaled(const ClumpTemplate& shape, Real s);

} // namespace abrade
