#pragma once
/// Basic numeric types shared by every module of abrade. All quantities are SI.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>

namespace abrade {

/// Floating-point type of all physical state.
using Real = double;
/// A 3-vector (position m, velocity m/s, force N, ...).
using Vec3 = Eigen::Matrix<Real, 3, 1>;
/// A 3x3 matrix (rotation, inertia tensor).
using Mat3 = Eigen::Matrix<Real, 3, 3>;
/// A unit quaternion: body-to-world rotation.
using Quat = Eigen::Quaternion<Real>;

/// Index of a body (clump) in the BodyStore.
using BodyId = std::int32_t;
/// Index of a member sphere in the SphereStore.
using SphereId = std::int32_t;
/// Index of a material in the material table.
using MaterialId = std::int32_t;

/// A non-negative 32-bit id (of a vertex, a triangle, a sphere...) as a container index.
constexpr std::size_t asIndex(std::int32_t i) {
    return static_cast<std::size_t>(i);
}

} // namespace abrade
