#include "abrade/io/VtkWriter.hpp"

#include "abrade/core/Error.hpp"

#include "IoTestSupport.hpp"

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <stdexcept>

namespace abrade {
namespace vtk_writer_test {

namespace fs = std::filesystem;

const test::DecodedArray& arrayNamed(const std::vector<test::DecodedArray>& arrays,
                                     const std::string& name) {
    for (const auto& array : arrays) {
        if (array.name == name) return array;
    }
    throw std::runtime_error("no DataArray " + name);
}

/// The start tag of the first element `element` in `xml`.
std::string startTag(const std::string& xml, const std::string& element) {
    const std::size_t start = xml.find("<" + element + " ");
    if (start == std::string::npos) return "";
    return xml.substr(start, xml.find('>', start) - start + 1);
}

/// Checks the array's declared size and type and that its doubles equal `expected` bit for bit.
void expectDoubles(const test::DecodedArray& array, const std::vector<double>& expected,
                   int components) {
    EXPECT_EQ(array.type, "Float64") << array.name;
    EXPECT_EQ(array.components, components) << array.name;
    EXPECT_EQ(array.header, array.data.size()) << array.name;
    const std::vector<double> values = test::valuesOf<double>(array.data);
    ASSERT_EQ(values.size(), expected.size()) << array.name;
    for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(values[i]),
                  std::bit_cast<std::uint64_t>(expected[i]))
            << array.name << "[" << i << "]";
    }
}

std::vector<double> flatten(const std::vector<Vec3>& vectors) {
    std::vector<double> flat;
    for (const Vec3& v : vectors)
        flat.insert(flat.end(), {v.x(), v.y(), v.z()});
    return flat;
}

TEST(VtkWriter, SpheresVtuParsesBackToTheSameArrays) {
    const fs::path directory = test::freshTestDirectory("VtkSpheres");
    const std::vector<Vec3> centres = {
        {0.1, 0.2, 0.3}, {-1e-3, 2.5, 1.0 / 3.0}, {0, 0, -0.0}, {7, 8, 9}, {1e-300, -1e300, 0.125}};
    const std::vector<Real> radii = {0.004, 0.005, 0.0045, 0.006, 1.0 / 7.0};
    const std::vector<std::int32_t> bodies = {0, 0, 1, 2, -1};
    const std::vector<Vec3> velocities = {
        {1, 2, 3}, {-4, 5, -6}, {0, 0, 0}, {0.1, 0.2, 0.3}, {1e-9, -1e-9, 3}};
    const std::vector<Real> wear = {0, 1e-12, 2e-12, 3e-12, 4e-12};
    SphereFrame frame{centres, radii, bodies, velocities, {{"wear_volume", wear}}};
    const fs::path path = directory / "spheres_000001.vtu";
    writeSpheresVtu(path, frame);
    EXPECT_EQ(test::directoryEntries(directory), std::vector<std::string>{"spheres_000001.vtu"});

    const std::string xml = test::readFileBytes(path);
    EXPECT_TRUE(xml.starts_with("<?xml version=\"1.0\"?>\n"));
    EXPECT_TRUE(test::tagsBalanced(xml));
    const std::string vtkFile = startTag(xml, "VTKFile");
    EXPECT_EQ(test::attributeOf(vtkFile, "type"), "UnstructuredGrid");
    EXPECT_EQ(test::attributeOf(vtkFile, "byte_order"), "LittleEndian");
    EXPECT_EQ(test::attributeOf(vtkFile, "header_type"), "UInt64");
    const std::string piece = startTag(xml, "Piece");
    EXPECT_EQ(test::attributeOf(piece, "NumberOfPoints"), "5");
    EXPECT_EQ(test::attributeOf(piece, "NumberOfCells"), "5");

    const std::vector<test::DecodedArray> arrays = test::decodeDataArrays(xml);
    ASSERT_EQ(arrays.size(), 8U);
    for (const auto& array : arrays)
        EXPECT_EQ(array.header, array.data.size()) << array.name;

    const auto& points = arrayNamed(arrays, "Points");
    EXPECT_EQ(points.section, "Points");
    expectDoubles(points, flatten(centres), 3);
    expectDoubles(arrayNamed(arrays, "radius"), radii, 1);
    expectDoubles(arrayNamed(arrays, "velocity"), flatten(velocities), 3);
    expectDoubles(arrayNamed(arrays, "wear_volume"), wear, 1);
    for (const char* name : {"radius", "velocity", "wear_volume", "body_id"}) {
        EXPECT_EQ(arrayNamed(arrays, name).section, "PointData") << name;
    }
    const auto& bodyArray = arrayNamed(arrays, "body_id");
    EXPECT_EQ(bodyArray.type, "Int32");
    EXPECT_EQ(test::valuesOf<std::int32_t>(bodyArray.data), bodies);

    const auto& connectivity = arrayNamed(arrays, "connectivity");
    EXPECT_EQ(connectivity.section, "Cells");
    EXPECT_EQ(connectivity.type, "Int64");
    EXPECT_EQ(test::valuesOf<std::int64_t>(connectivity.data),
              (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
    EXPECT_EQ(test::valuesOf<std::int64_t>(arrayNamed(arrays, "offsets").data),
              (std::vector<std::int64_t>{1, 2, 3, 4, 5}));
    const auto& types = arrayNamed(arrays, "types");
    EXPECT_EQ(types.type, "UInt8");
    EXPECT_EQ(test::valuesOf<std::uint8_t>(types.data), std::vector<std::uint8_t>(5, 1));
}

TEST(VtkWriter, EmptySphereFrameIsValid) {
    const fs::path path = test::freshTestDirectory("VtkEmpty") / "empty.vtu";
    writeSpheresVtu(path, SphereFrame{});
    const std::string xml = test::readFileBytes(path);
    EXPECT_TRUE(test::tagsBalanced(xml));
    EXPECT_EQ(test::attributeOf(startTag(xml, "Piece"), "NumberOfPoints"), "0");
    const std::vector<test::DecodedArray> arrays = test::decodeDataArrays(xml);
    EXPECT_EQ(arrays.size(), 7U);
    for (const auto& array : arrays) {
        EXPECT_EQ(array.header, 0U) << array.name;
        EXPECT_TRUE(array.data.empty()) << array.name;
    }
}

TEST(VtkWriter, TrianglesVtuParsesBackToTheSameArrays) {
    const fs::path path = test::freshTestDirectory("VtkTriangles") / "walls.vtu";
    // A tetrahedron's surface: 4 vertices, 4 faces, two walls.
    const std::vector<Vec3> vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.5}};
    const std::vector<std::array<std::int32_t, 3>> triangles = {
        {0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    const std::vector<std::int32_t> walls = {0, 1, 1, 7};
    writeTrianglesVtu(path, TriangleSoup{vertices, triangles, walls});

    const std::string xml = test::readFileBytes(path);
    EXPECT_TRUE(test::tagsBalanced(xml));
    const std::string piece = startTag(xml, "Piece");
    EXPECT_EQ(test::attributeOf(piece, "NumberOfPoints"), "4");
    EXPECT_EQ(test::attributeOf(piece, "NumberOfCells"), "4");
    const std::vector<test::DecodedArray> arrays = test::decodeDataArrays(xml);
    ASSERT_EQ(arrays.size(), 5U);
    expectDoubles(arrayNamed(arrays, "Points"), flatten(vertices), 3);
    const auto& wallArray = arrayNamed(arrays, "wall_id");
    EXPECT_EQ(wallArray.section, "CellData");
    EXPECT_EQ(wallArray.type, "Int32");
    EXPECT_EQ(test::valuesOf<std::int32_t>(wallArray.data), walls);
    EXPECT_EQ(test::valuesOf<std::int64_t>(arrayNamed(arrays, "connectivity").data),
              (std::vector<std::int64_t>{0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2}));
    EXPECT_EQ(test::valuesOf<std::int64_t>(arrayNamed(arrays, "offsets").data),
              (std::vector<std::int64_t>{3, 6, 9, 12}));
    EXPECT_EQ(test::valuesOf<std::uint8_t>(arrayNamed(arrays, "types").data),
              std::vector<std::uint8_t>(4, 5));
}

TEST(VtkWriter, RejectsInconsistentInput) {
    const fs::path directory = test::freshTestDirectory("VtkReject");
    const std::vector<Vec3> two = {{0, 0, 0}, {1, 1, 1}};
    const std::vector<Real> radii = {1, 1}, oneRadius = {1};
    const std::vector<std::int32_t> bodies = {0, 1};
    EXPECT_THROW(writeSpheresVtu(directory / "a.vtu", SphereFrame{two, oneRadius, bodies, two, {}}),
                 std::invalid_argument);
    EXPECT_THROW(writeSpheresVtu(directory / "b.vtu",
                                 SphereFrame{two, radii, bodies, two, {{"radius", radii}}}),
                 std::invalid_argument);
    EXPECT_THROW(writeSpheresVtu(directory / "c.vtu",
                                 SphereFrame{two, radii, bodies, two, {{"wear", oneRadius}}}),
                 std::invalid_argument);
    const std::vector<std::array<std::int32_t, 3>> outOfRange = {{0, 1, 2}};
    const std::vector<std::int32_t> oneWall = {0};
    EXPECT_THROW(writeTrianglesVtu(directory / "d.vtu", TriangleSoup{two, outOfRange, oneWall}),
                 std::invalid_argument);
    const std::vector<std::array<std::int32_t, 3>> valid = {{0, 1, 0}};
    EXPECT_THROW(writeTrianglesVtu(directory / "e.vtu", TriangleSoup{two, valid, bodies}),
                 std::invalid_argument);
    EXPECT_TRUE(test::directoryEntries(directory).empty());
    EXPECT_THROW(writeSpheresVtu(directory / "missing" / "f.vtu", SphereFrame{}), InputError);
}

TEST(PvdSeries, ListsTheFramesAddedAndIsValidAtEveryStep) {
    const fs::path directory = test::freshTestDirectory("PvdFrames");
    const fs::path path = directory / "run.pvd";
    PvdSeries series(path);
    std::string xml = test::readFileBytes(path);
    EXPECT_TRUE(test::tagsBalanced(xml));
    EXPECT_EQ(xml.find("<DataSet"), std::string::npos);

    const std::vector<double> times = {0.0, 1e-3, 0.1 + 0.2};
    series.addFrame(times[0], "frames/spheres_0.vtu");
    series.addFrame(times[1], "frames/spheres_1.vtu");
    series.addFrame(times[1], "frames/walls_1.vtu", 1);
    series.addFrame(times[2], "frames/a&b.vtu");
    EXPECT_EQ(series.frameCount(), 4U);
    EXPECT_THROW(series.addFrame(std::nan(""), "x.vtu"), std::invalid_argument);
    EXPECT_THROW(series.addFrame(1.0, ""), std::invalid_argument);
    EXPECT_EQ(series.frameCount(), 4U);

    xml = test::readFileBytes(path);
    EXPECT_TRUE(test::tagsBalanced(xml));
    EXPECT_EQ(test::attributeOf(startTag(xml, "VTKFile"), "type"), "Collection");
    std::vector<std::string> tags;
    for (std::size_t at = xml.find("<DataSet "); at != std::string::npos;
         at = xml.find("<DataSet ", at + 1)) {
        tags.push_back(xml.substr(at, xml.find('>', at) - at + 1));
    }
    ASSERT_EQ(tags.size(), 4U);
    const std::vector<double> expectedTimes = {times[0], times[1], times[1], times[2]};
    const std::vector<std::string> files = {"frames/spheres_0.vtu", "frames/spheres_1.vtu",
                                            "frames/walls_1.vtu", "frames/a&amp;b.vtu"};
    const std::vector<std::string> parts = {"0", "0", "1", "0"};
    for (std::size_t i = 0; i < tags.size(); ++i) {
        const double time = std::strtod(test::attributeOf(tags[i], "timestep").c_str(), nullptr);
        EXPECT_EQ(std::bit_cast<std::uint64_t>(time),
                  std::bit_cast<std::uint64_t>(expectedTimes[i]));
        EXPECT_EQ(test::attributeOf(tags[i], "file"), files[i]);
        EXPECT_EQ(test::attributeOf(tags[i], "part"), parts[i]);
    }
    EXPECT_EQ(test::directoryEntries(directory), std::vector<std::string>{"run.pvd"});
}

TEST(PvdSeries, MissingDirectoryGivesInputError) {
    const fs::path path = test::freshTestDirectory("PvdMissing") / "absent" / "run.pvd";
    try {
        PvdSeries series(path);
        FAIL() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos);
    }
}

} // namespace vtk_writer_test
} // namespace abrade
