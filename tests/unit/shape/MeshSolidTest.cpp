#include "abrade/shape/MeshSolid.hpp"
#include "support/InputErrorMessage.hpp"

#include "abrade/core/Error.hpp"
#include "abrade/io/StlReader.hpp"

#include "SolidFixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace abrade {
namespace mesh_solid_test {

namespace fs = std::filesystem;
using namespace abrade::test;

using test::inputErrorMessage;

/// Writes `mesh` as an ASCII STL, reads it back and checks it: the path the command line
/// takes. Returns the error message.
std::string checkThroughStl(const std::string& test, const TriangleMesh& mesh, fs::path& path) {
    path = scratchDirectory(test) / "mesh.stl";
    writeAsciiStl(path, mesh);
    return inputErrorMessage([&] { checkClosedSolid(readStl(path), path.string()); });
}

std::size_t at(std::int32_t i) {
    return static_cast<std::size_t>(i);
}

TEST(MeshSolid, OpenSurfaceIsAnInputErrorNamingTheFileAndEdge) {
    TriangleMesh mesh = icosphere(1.0, 1);
    mesh.triangles.pop_back();
    fs::path path;
    const std::string message = checkThroughStl("solid_open", mesh, path);
    EXPECT_NE(message.find(path.string() + ": open surface: edge between vertices "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("belongs to 1 triangle"), std::string::npos) << message;
}

TEST(MeshSolid, InconsistentOrientationIsAnInputError) {
    TriangleMesh mesh = icosphere(1.0, 1);
    std::swap(mesh.triangles[5][1], mesh.triangles[5][2]);
    fs::path path;
    const std::string message = checkThroughStl("solid_inconsistent", mesh, path);
    EXPECT_NE(message.find(path.string() + ": inconsistent orientation: triangles "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("5"), std::string::npos) << message;
}

TEST(MeshSolid, FlatPillowOfZeroVolumeIsAnInputError) {
    // Two coincident triangles facing opposite ways: closed and consistently oriented.
    TriangleMesh pillow;
    pillow.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    pillow.triangles = {{0, 1, 2}, {0, 2, 1}};
    fs::path path;
    const std::string message = checkThroughStl("solid_pillow", pillow, path);
    EXPECT_NE(message.find(path.string() + ": zero volume"), std::string::npos) << message;
}

TEST(MeshSolid, DegenerateTriangleIsAnInputError) {
    // A tetrahedron with one face split at a point on its edge: the sliver is collinear.
    TriangleMesh mesh;
    mesh.vertices = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 0, 0)};
    mesh.triangles = {{0, 2, 1}, {0, 4, 3}, {4, 1, 3}, {1, 2, 3}, {0, 3, 2}, {0, 1, 4}};
    const std::string message = inputErrorMessage([&] { checkClosedSolid(mesh, "sliver.stl"); });
    EXPECT_NE(message.find("sliver.stl: degenerate triangle 5"), std::string::npos) << message;
}

TEST(MeshSolid, RepeatedVertexIsADegenerateTriangle) {
    TriangleMesh mesh = icosphere(1.0, 0);
    mesh.triangles[3][1] = mesh.triangles[3][0];
    const std::string message = inputErrorMessage([&] { checkClosedSolid(mesh, "rep.stl"); });
    EXPECT_NE(message.find("rep.stl: degenerate triangle 3: vertex"), std::string::npos) << message;
}

TEST(MeshSolid, EdgeOfThreeTrianglesIsAnInputError) {
    TriangleMesh mesh = icosphere(1.0, 0);
    const auto t = mesh.triangles[0];
    mesh.vertices.push_back(Vec3(3, 3, 3));
    mesh.triangles.push_back({t[1], t[0], static_cast<std::int32_t>(mesh.vertices.size() - 1)});
    const std::string message = inputErrorMessage([&] { checkClosedSolid(mesh, "fin.stl"); });
    EXPECT_NE(message.find("fin.stl: not a closed solid"), std::string::npos) << message;
    EXPECT_NE(message.find("shared by 3 triangles"), std::string::npos) << message;
}

TEST(MeshSolid, TwoSeparatePiecesAreAnInputError) {
    TriangleMesh mesh = icosphere(1.0, 1);
    const TriangleMesh other = icosphere(1.0, 1, Vec3(5, 0, 0));
    const auto offset = static_cast<std::int32_t>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
    for (auto t : reversed(other).triangles)
        mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    const std::string message = inputErrorMessage([&] { checkClosedSolid(mesh, "two.stl"); });
    EXPECT_NE(message.find("two.stl: the surface has 2 separate pieces"), std::string::npos)
        << message;
}

TEST(MeshSolid, NonFiniteVertexIsAnInputError) {
    TriangleMesh mesh = icosphere(1.0, 0);
    mesh.vertices[4].x() = std::nan("");
    const std::string message = inputErrorMessage([&] { checkClosedSolid(mesh, "nan.stl"); });
    EXPECT_NE(message.find("nan.stl: vertex 4 (nan"), std::string::npos) << message;
}

TEST(MeshSolid, InwardSurfaceIsFlippedWithANote) {
    const TriangleMesh outward = icosphere(0.5, 2);
    const ClosedSolid solid = checkClosedSolid(reversed(outward), "inward.stl");
    ASSERT_EQ(solid.notes.size(), 1u);
    EXPECT_NE(solid.notes[0].find("oriented inwards"), std::string::npos) << solid.notes[0];
    EXPECT_EQ(solid.mesh.triangles, outward.triangles);
    EXPECT_GT(solidMassProperties(solid.mesh, 1.0).volume, 0.0);
    EXPECT_TRUE(checkClosedSolid(outward, "outward.stl").notes.empty());
}

TEST(MeshSolid, UnusedVerticesAreRemovedWithANote) {
    TriangleMesh mesh = icosphere(1.0, 1);
    mesh.vertices.insert(mesh.vertices.begin(), Vec3(9, 9, 9));
    for (auto& t : mesh.triangles) {
        for (auto& v : t)
            ++v;
    }
    const ClosedSolid solid = checkClosedSolid(mesh, "extra.stl");
    ASSERT_EQ(solid.notes.size(), 1u);
    EXPECT_NE(solid.notes[0].find("removed 1 vertices"), std::string::npos);
    EXPECT_EQ(solid.mesh.vertices, icosphere(1.0, 1).vertices);
}

TEST(MeshSolid, RotatedShiftedBoxHasTheAnalyticMassProperties) {
    const Vec3 sides(0.05, 0.03, 0.02);
    const Mat3 rotation = tiltedRotation();
    const Vec3 shift(1.7, -2.3, 0.9); // far from the origin, compared with the size
    const TriangleMesh box = moved(subdividedBox(Vec3::Zero(), sides, 3), rotation, shift);
    const Real density = 2650;
    const MassProperties props = solidMassProperties(checkClosedSolid(box, "box").mesh, density);

    const Real volume = sides.prod();
    const Real mass = density * volume;
    const Vec3 sq = sides.cwiseProduct(sides);
    const Mat3 bodyInertia =
        Vec3(sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y()).asDiagonal() * (mass / 12);
    const Mat3 expected = rotation * bodyInertia * rotation.transpose();
    EXPECT_NEAR(props.volume / volume, 1.0, 1e-12);
    EXPECT_NEAR(props.mass / mass, 1.0, 1e-12);
    EXPECT_LT((props.centroid - (shift + rotation * (0.5 * sides))).norm(), 1e-12);
    EXPECT_LT((props.inertia - expected).norm() / expected.norm(), 1e-10);
    // Principal moments ascending: about the longest side (x) the moment is smallest.
    EXPECT_NEAR(props.principalMoments[0] / bodyInertia(0, 0), 1.0, 1e-10);
    EXPECT_NEAR(props.principalMoments[2] / bodyInertia(2, 2), 1.0, 1e-10);
    EXPECT_NEAR(std::abs(props.principalAxes.col(0).dot(rotation.col(0))), 1.0, 1e-10);
    EXPECT_NEAR(props.principalAxes.determinant(), 1.0, 1e-12);
}

TEST(MeshSolid, CubeHasIsotropicInertiaOfSideSquaredOverSix) {
    const Real side = 0.04;
    const MassProperties props =
        solidMassProperties(subdividedBox(Vec3::Constant(-0.01), Vec3::Constant(0.03), 5), 1.0);
    const Real volume = side * side * side;
    EXPECT_NEAR(props.volume / volume, 1.0, 1e-12);
    EXPECT_LT((props.centroid - Vec3::Constant(0.01)).norm(), 1e-15);
    EXPECT_LT((props.inertia - volume * side * side / 6 * Mat3::Identity()).norm(),
              1e-12 * volume * side * side);
}

/// Sum over faces of area x (distance of the face plane from `centre`) / 3: the pyramids from
/// the centre, an independent route to the polyhedron's volume.
Real pyramidVolume(const TriangleMesh& mesh, const Vec3& centre) {
    Real volume = 0;
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[at(t[0])];
        const Vec3 n = (mesh.vertices[at(t[1])] - a).cross(mesh.vertices[at(t[2])] - a);
        volume += 0.5 * n.norm() * (a - centre).dot(n.normalized()) / 3;
    }
    return volume;
}

TEST(MeshSolid, IcosphereConvergesToTheSphere) {
    const Real r = 0.02;
    const Vec3 centre(0.3, -0.2, 0.1);
    const Real sphereVolume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    Real previousError = 0;
    for (int levels = 3; levels <= 5; ++levels) {
        const TriangleMesh mesh = icosphere(r, levels, centre);
        const MassProperties props = solidMassProperties(mesh, 1.0);
        // The polyhedron exactly, by another decomposition.
        EXPECT_NEAR(props.volume / pyramidVolume(mesh, centre), 1.0, 1e-12);
        EXPECT_LT((props.centroid - centre).norm(), 1e-12 * r);
        // Inscribed polyhedron: volume and moment below the sphere's, the error falling
        // about 4x per level (edge length halves, the sagitta quarters).
        const Real error = 1 - props.volume / sphereVolume;
        const Real momentError = 1 - props.principalMoments[0] / (0.4 * sphereVolume * r * r);
        EXPECT_GT(error, 0);
        EXPECT_GT(momentError, 0);
        EXPECT_LT((props.principalMoments[2] - props.principalMoments[0]) /
                      props.principalMoments[0],
                  1e-3 * error);
        if (previousError > 0) {
            EXPECT_NEAR(previousError / error, 4.0, 0.2);
        }
        previousError = error;
        if (levels == 5) {
            EXPECT_LT(error, 1e-3);
            EXPECT_LT(momentError, 2e-3);
            RecordProperty("volumeErrorLevel5", std::to_string(error));
        }
    }
}

TEST(MeshSolid, SubdivisionKeepsTheSolid) {
    const TriangleMesh box =
        moved(subdividedBox(Vec3::Zero(), Vec3(3, 2, 1), 1), tiltedRotation(), Vec3(1, 2, 3));
    const TriangleMesh fine = subdivided(box);
    EXPECT_EQ(fine.triangles.size(), 4 * box.triangles.size());
    EXPECT_EQ(fine.vertices.size(), box.vertices.size() + box.triangles.size() * 3 / 2);
    const ClosedSolid solid = checkClosedSolid(fine, "fine");
    EXPECT_TRUE(solid.notes.empty());
    EXPECT_NEAR(solidMassProperties(fine, 1.0).volume, 6.0, 1e-12);
    EXPECT_LT(
        (solidMassProperties(fine, 1.0).inertia - solidMassProperties(box, 1.0).inertia).norm(),
        1e-12);
}

} // namespace mesh_solid_test
} // namespace abrade
