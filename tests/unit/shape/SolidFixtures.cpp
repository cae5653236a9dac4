#include "SolidFixtures.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>

namespace abrade::test {

namespace {

std::size_t at(std::int32_t i) {
    return static_cast<std::size_t>(i);
}

/// The 20 faces of the icosahedron with vertices (0, +-1, +-phi) and cyclic permutations,
/// found as the triples of vertices at mutual distance 2 and oriented outwards.
TriangleMesh icosahedron() {
    const Real phi = 0.5 * (1 + std::sqrt(5.0));
    TriangleMesh mesh;
    for (const Real s : {-1.0, 1.0}) {
        for (const Real t : {-1.0, 1.0}) {
            mesh.vertices.emplace_back(0, s, t * phi);
            mesh.vertices.emplace_back(s, t * phi, 0);
            mesh.vertices.emplace_back(t * phi, 0, s);
        }
    }
    const auto n = static_cast<std::int32_t>(mesh.vertices.size());
    auto edge = [&](std::int32_t i, std::int32_t j) {
        return std::abs((mesh.vertices[at(i)] - mesh.vertices[at(j)]).norm() - 2.0) < 1e-9;
    };
    for (std::int32_t i = 0; i < n; ++i) {
        for (std::int32_t j = i + 1; j < n; ++j) {
            for (std::int32_t k = j + 1; k < n; ++k) {
                if (!edge(i, j) || !edge(j, k) || !edge(k, i)) continue;
                const Vec3& a = mesh.vertices[at(i)];
                const Vec3& b = mesh.vertices[at(j)];
                const Vec3& c = mesh.vertices[at(k)];
                if ((b - a).cross(c - a).dot(a + b + c) > 0)
                    mesh.triangles.push_back({i, j, k});
                else
                    mesh.triangles.push_back({i, k, j});
            }
        }
    }
    if (mesh.triangles.size() != 20) throw std::logic_error("icosahedron: wrong face count");
    return mesh;
}

/// Splits every triangle into four; midpoints projected onto the unit sphere.
TriangleMesh splitOnUnitSphere(const TriangleMesh& mesh) {
    TriangleMesh out;
    out.vertices = mesh.vertices;
    std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> midpoints;
    auto midpoint = [&](std::int32_t u, std::int32_t v) {
        const auto key = std::minmax(u, v);
        const auto found = midpoints.find(key);
        if (found != midpoints.end()) return found->second;
        const auto id = static_cast<std::int32_t>(out.vertices.size());
        out.vertices.push_back((mesh.vertices[at(u)] + mesh.vertices[at(v)]).normalized());
        midpoints.emplace(key, id);
        return id;
    };
    for (const auto& t : mesh.triangles) {
        const std::int32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                           ca = midpoint(t[2], t[0]);
        out.triangles.push_back({t[0], ab, ca});
        out.triangles.push_back({ab, t[1], bc});
        out.triangles.push_back({ca, bc, t[2]});
        out.triangles.push_back({ab, bc, ca});
    }
    return out;
}

TriangleMesh unitIcosphere(int levels) {
    TriangleMesh mesh = icosahedron();
    for (Vec3& p : mesh.vertices)
        p.normalize();
    for (int l = 0; l < levels; ++l)
        mesh = splitOnUnitSphere(mesh);
    return mesh;
}

} // namespace

TriangleMesh icosphere(Real radius, int levels, const Vec3& centre) {
    TriangleMesh mesh = unitIcosphere(levels);
    for (Vec3& p : mesh.vertices)
        p = centre + radius * p;
    return mesh;
}

TriangleMesh ellipsoid(const Vec3& semiAxes, int levels, const Mat3& rotation, const Vec3& shift) {
    TriangleMesh mesh = unitIcosphere(levels);
    for (Vec3& p : mesh.vertices)
        p = rotation * semiAxes.cwiseProduct(p) + shift;
    return mesh;
}

TriangleMesh subdividedBox(const Vec3& lo, const Vec3& hi, int cells) {
    TriangleMesh mesh;
    std::map<std::array<int, 3>, std::int32_t> ids;
    auto vertex = [&](std::array<int, 3> lattice) {
        const auto found = ids.find(lattice);
        if (found != ids.end()) return found->second;
        const auto id = static_cast<std::int32_t>(mesh.vertices.size());
        Vec3 p;
        for (int a = 0; a < 3; ++a)
            p[a] = lo[a] + (hi[a] - lo[a]) * Real(lattice[a]) / Real(cells);
        mesh.vertices.push_back(p);
        ids.emplace(lattice, id);
        return id;
    };
    for (int axis = 0; axis < 3; ++axis) {
        // e_u x e_v = e_axis, so counter-clockwise in (u, v) faces +axis.
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (const int side : {0, cells}) {
            for (int i = 0; i < cells; ++i) {
                for (int j = 0; j < cells; ++j) {
                    std::array<std::array<int, 3>, 4> corner{};
                    const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
                    for (int c = 0; c < 4; ++c) {
                        corner[c][axis] = side;
                        corner[c][u] = i + du[c];
                        corner[c][v] = j + dv[c];
                    }
                    const std::int32_t q0 = vertex(corner[0]), q1 = vertex(corner[1]),
                                       q2 = vertex(corner[2]), q3 = vertex(corner[3]);
                    if (side == cells) {
                        mesh.triangles.push_back({q0, q1, q2});
                        mesh.triangles.push_back({q0, q2, q3});
                    } else {
                        mesh.triangles.push_back({q0, q2, q1});
                        mesh.triangles.push_back({q0, q3, q2});
                    }
                }
            }
        }
    }
    return mesh;
}

TriangleMesh roughStone(const Vec3& semiAxes, int levels, Real relief, std::uint64_t seed) {
    TriangleMesh mesh = unitIcosphere(levels);
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<Real> uniform(-1.0, 1.0);
    struct Wave {
        Vec3 frequency;
        Real phase, amplitude;
    };
    std::vector<Wave> waves;
    for (int k = 0; k < 12; ++k) {
        const Vec3 direction = Vec3(uniform(random), uniform(random), uniform(random)).normalized();
        waves.push_back({(2.0 + 1.5 * (uniform(random) + 1)) * direction,
                         std::numbers::pi * uniform(random), 0.5 + 0.5 * uniform(random)});
    }
    Real total = 0;
    for (const Wave& w : waves)
        total += w.amplitude;
    for (Vec3& p : mesh.vertices) {
        Real f = 0;
        for (const Wave& w : waves)
            f += w.amplitude * std::cos(w.frequency.dot(p) + w.phase);
        p = semiAxes.cwiseProduct(p) * (1 + relief * f / total);
    }
    return mesh;
}

TriangleMesh moved(const TriangleMesh& mesh, const Mat3& rotation, const Vec3& shift) {
    TriangleMesh out = mesh;
    for (Vec3& p : out.vertices)
        p = rotation * p + shift;
    return out;
}

TriangleMesh reversed(const TriangleMesh& mesh) {
    TriangleMesh out = mesh;
    for (auto& t : out.triangles)
        std::swap(t[1], t[2]);
    return out;
}

Mat3 tiltedRotation() {
    return Eigen::AngleAxis<Real>(0.83, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
}

void writeAsciiStl(const std::filesystem::path& path, const TriangleMesh& mesh) {
    std::string text = "solid test\n";
    char line[200];
    for (const auto& t : mesh.triangles) {
        text += "  facet normal 0 0 0\n    outer loop\n";
        for (const std::int32_t v : t) {
            const Vec3& p = mesh.vertices[at(v)];
            std::snprintf(line, sizeof line, "      vertex %.17g %.17g %.17g\n", p.x(), p.y(),
                          p.z());
            text += line;
        }
        text += "    endloop\n  endfacet\n";
    }
    text += "endsolid test\n";
    writeBytes(path, text);
}

std::string binaryStlBytes(const TriangleMesh& mesh, std::string_view header) {
    std::string bytes(80, ' ');
    bytes.replace(0, std::min<std::size_t>(header.size(), 80), header.substr(0, 80));
    auto put32 = [&](std::uint32_t value) {
        for (int b = 0; b < 4; ++b)
            bytes.push_back(static_cast<char>((value >> (8 * b)) & 0xffu));
    };
    auto putFloat = [&](Real value) {
        put32(std::bit_cast<std::uint32_t>(static_cast<float>(value)));
    };
    put32(static_cast<std::uint32_t>(mesh.triangles.size()));
    for (const auto& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k)
            putFloat(0.0);
        for (const std::int32_t v : t) {
            for (int a = 0; a < 3; ++a)
                putFloat(mesh.vertices[at(v)][a]);
        }
        bytes.push_back('\0');
        bytes.push_back('\0');
    }
    return bytes;
}

void writeBytes(const std::filesystem::path& path, std::string_view bytes) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) throw std::runtime_error("test cannot write " + path.string());
    std::fwrite(bytes.data(), 1, bytes.size(), file);
    std::fclose(file);
}

std::filesystem::path scratchDirectory(std::string_view name) {
    const std::filesystem::path directory =
        std::filesystem::path(ABRADE_TEST_OUTPUT_DIR) / "shape" / std::string(name);
    std::filesystem::remove_all(directory);
    std::filesystem::create_directories(directory);
    return directory;
}

} // namespace abrade::test
