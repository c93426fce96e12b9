// Tests of tipforge/io/mesh_io.hpp: every reader and writer round trip, every bad input, atomic
// writes, and the real reference meshes when ../shared/data is present.

#include "tipforge/io/mesh_io.hpp"

#include "expect_error.hpp"
#include "test_support.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/core/log.hpp"
#include "tipforge/core/mesh_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace tipforge {
namespace {
namespace fs = std::filesystem;
using ::tipforge::testing::fresh_temp_dir;

// ---------------------------------------------------------------------------------------------
// Fixtures written by the tests themselves

/// Axis-aligned box [origin, origin + size], outward counter-clockwise faces.
TriangleMesh make_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d unit((i == 1 || i == 2 || i == 5 || i == 6) ? 1.0 : 0.0,
                               (i == 2 || i == 3 || i == 6 || i == 7) ? 1.0 : 0.0, i >= 4 ? 1.0 : 0.0);
    mesh.vertices.push_back(origin + unit.cwiseProduct(size));
  }
  mesh.faces = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  return mesh;
}

/// UV sphere of radius r about `center`, closed and outward oriented.
TriangleMesh make_sphere(const Eigen::Vector3d& center, double r, int rings, int segments) {
  TriangleMesh mesh;
  const double pi = 3.14159265358979323846;
  mesh.vertices.push_back(center + Eigen::Vector3d(0, 0, r));
  for (int i = 1; i < rings; ++i) {
    const double theta = pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * pi * j / segments;
      mesh.vertices.push_back(center + r * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                           std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  mesh.vertices.push_back(center + Eigen::Vector3d(0, 0, -r));
  const int south = static_cast<int>(mesh.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) mesh.faces.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      mesh.faces.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      mesh.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < segments; ++j) mesh.faces.push_back({south, ring(rings - 1, j + 1), ring(rings - 1, j)});
  return mesh;
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

/// Binary STL of `mesh` with the given 80-byte header text and an optional override of the count.
std::string binary_stl(const TriangleMesh& mesh, const std::string& header_text, std::int64_t count = -1) {
  std::string out = header_text;
  out.resize(80, ' ');
  put(out, static_cast<std::uint32_t>(count >= 0 ? count : static_cast<std::int64_t>(mesh.faces.size())));
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) put(out, 0.0F);
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(mesh.corner(f, c)[k]));
    }
    put(out, std::uint16_t{0});
  }
  return out;
}

std::string ascii_stl(const TriangleMesh& mesh) {
  std::ostringstream out;
  out.precision(9);
  out << "solid test part\n";
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    out << "  facet normal 0 0 0\n    outer loop\n";
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d& p = mesh.corner(f, c);
      out << "      vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid test part\n";
  return out.str();
}

std::string base64(const std::string& data) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 3) {
    std::uint32_t chunk = static_cast<std::uint8_t>(data[i]) << 16;
    if (i + 1 < data.size()) chunk |= static_cast<std::uint8_t>(data[i + 1]) << 8;
    if (i + 2 < data.size()) chunk |= static_cast<std::uint8_t>(data[i + 2]);
    out += table[(chunk >> 18) & 63];
    out += table[(chunk >> 12) & 63];
    out += i + 1 < data.size() ? table[(chunk >> 6) & 63] : '=';
    out += i + 2 < data.size() ? table[chunk & 63] : '=';
  }
  return out;
}

/// glTF 2.0 buffer (uint32 indices then float positions) and JSON for `mesh`, one node translated
/// by `translation`; `uri` empty means the buffer is a GLB BIN chunk.
struct GltfParts {
  std::string json;
  std::string buffer;
};

GltfParts gltf_parts(const TriangleMesh& mesh, const Eigen::Vector3d& translation, bool embed_base64) {
  GltfParts parts;
  for (const auto& face : mesh.faces) {
    for (const int v : face) put(parts.buffer, static_cast<std::uint32_t>(v));
  }
  const std::size_t index_bytes = parts.buffer.size();
  Eigen::Vector3d lo = mesh.vertices.front();
  Eigen::Vector3d hi = lo;
  for (const auto& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) put(parts.buffer, static_cast<float>(v[k]));
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  std::ostringstream json;
  json << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
       << R"("nodes":[{"mesh":0,"translation":[)" << translation.x() << ',' << translation.y() << ',' << translation.z()
       << "]}],"
       << R"("meshes":[{"primitives":[{"attributes":{"POSITION":1},"indices":0,"mode":4}]}],)"
       << R"("buffers":[{)";
  if (embed_base64) json << R"("uri":"data:application/octet-stream;base64,)" << base64(parts.buffer) << "\",";
  json << R"("byteLength":)" << parts.buffer.size() << "}],"
       << R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" << index_bytes << R"(,"target":34963},)"
       << R"({"buffer":0,"byteOffset":)" << index_bytes << R"(,"byteLength":)" << parts.buffer.size() - index_bytes
       << R"(,"target":34962}],)"
       << R"("accessors":[{"bufferView":0,"componentType":5125,"count":)" << 3 * mesh.faces.size()
       << R"(,"type":"SCALAR"},)"
       << R"({"bufferView":1,"componentType":5126,"count":)" << mesh.vertices.size() << R"(,"type":"VEC3","min":[)"
       << lo.x() << ',' << lo.y() << ',' << lo.z() << R"(],"max":[)" << hi.x() << ',' << hi.y() << ',' << hi.z()
       << "]}]}";
  parts.json = json.str();
  return parts;
}

std::string glb(const TriangleMesh& mesh, const Eigen::Vector3d& translation) {
  GltfParts parts = gltf_parts(mesh, translation, false);
  while (parts.json.size() % 4 != 0) parts.json += ' ';
  while (parts.buffer.size() % 4 != 0) parts.buffer += '\0';
  std::string out = "glTF";
  put(out, std::uint32_t{2});
  put(out, static_cast<std::uint32_t>(12 + 8 + parts.json.size() + 8 + parts.buffer.size()));
  put(out, static_cast<std::uint32_t>(parts.json.size()));
  out += "JSON";
  out += parts.json;
  put(out, static_cast<std::uint32_t>(parts.buffer.size()));
  out += std::string("BIN\0", 4);
  out += parts.buffer;
  return out;
}

/// Largest distance from a vertex of `a` to the nearest vertex of `b`.
double one_sided_distance(const TriangleMesh& a, const TriangleMesh& b) {
  double worst = 0.0;
  for (const auto& p : a.vertices) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : b.vertices) best = std::min(best, (p - q).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

/// Vertex sets, bounding boxes, volume and closedness agree within `tol` (mm).
void expect_same_shape(const TriangleMesh& expected, const TriangleMesh& actual, double tol) {
  EXPECT_LE(one_sided_distance(expected, actual), tol);
  EXPECT_LE(one_sided_distance(actual, expected), tol);
  const auto a = bounding_box(expected);
  const auto b = bounding_box(actual);
  EXPECT_LE((a.min() - b.min()).cwiseAbs().maxCoeff(), tol);
  EXPECT_LE((a.max() - b.max()).cwiseAbs().maxCoeff(), tol);
  const double volume = signed_volume(expected);
  EXPECT_NEAR(signed_volume(actual), volume, 1e-4 * std::abs(volume) + tol);
  EXPECT_EQ(report_mesh(actual).closed, report_mesh(expected).closed);
  EXPECT_EQ(actual.faces.size(), expected.faces.size());
}

/// Runs `f`, expects an exception of type E whose message contains `needle`.
template <typename E>
void expect_error(const std::function<void()>& f, const std::string& needle) {
  EXPECT_TRUE(testing::throws_naming<E>(f, "the expected error type", {needle}));
}

/// Captures log warnings for the lifetime of the object.
class WarningCapture {
 public:
  WarningCapture() {
    set_log_sink([this](LogLevel level, const std::string& message) {
      if (level == LogLevel::warning) messages.push_back(message);
    });
  }
  ~WarningCapture() { set_log_sink({}); }
  WarningCapture(const WarningCapture&) = delete;
  WarningCapture& operator=(const WarningCapture&) = delete;
  std::vector<std::string> messages;
};

bool any_contains(const std::vector<std::string>& lines, const std::string& needle) {
  for (const auto& line : lines) {
    if (line.find(needle) != std::string::npos) return true;
  }
  return false;
}

const TriangleMesh& test_box() {
  static const TriangleMesh box = make_box({12.345, -7.5, 3.25}, {20.1, 10.5, 4.75});
  return box;
}

// ---------------------------------------------------------------------------------------------
// Units

TEST(ParseLengthUnit, NamesAndNumbers) {
  EXPECT_DOUBLE_EQ(parse_length_unit("m"), 1000.0);
  EXPECT_DOUBLE_EQ(parse_length_unit("cm"), 10.0);
  EXPECT_DOUBLE_EQ(parse_length_unit("mm"), 1.0);
  EXPECT_DOUBLE_EQ(parse_length_unit("in"), 25.4);
  EXPECT_DOUBLE_EQ(parse_length_unit("25.4"), 25.4);
  EXPECT_DOUBLE_EQ(parse_length_unit(" 0.5 "), 0.5);
  EXPECT_DOUBLE_EQ(parse_length_unit("1e3"), 1000.0);
}

TEST(ParseLengthUnit, RejectsOtherTextNamingTheField) {
  for (const char* bad : {"", "ft", "-1", "0", "nan", "inf", "1e999", "2mm", "m m"}) {
    expect_error<InvalidInput>([&] { (void)parse_length_unit(bad, "objects[0].unit"); }, "objects[0].unit");
  }
}

// ---------------------------------------------------------------------------------------------
// Round trips through our writers

TEST(MeshIo, BinaryStlRoundTrip) {
  const fs::path path = fresh_temp_dir() / "box.stl";
  write_stl(path, test_box());
  EXPECT_EQ(fs::file_size(path), 84U + 50U * test_box().faces.size());
  EXPECT_NE(read_bytes(path).rfind("solid", 0), 0U) << "a binary STL header must not start with 'solid'";
  const MeshLoadResult loaded = load_mesh(path);
  expect_same_shape(test_box(), loaded.mesh, 1e-5);
  EXPECT_EQ(loaded.degenerate_faces_dropped, 0U);
  EXPECT_TRUE(report_mesh(loaded.mesh).consistently_oriented);
}

TEST(MeshIo, SphereRoundTripThroughEveryWriter) {
  const TriangleMesh sphere = make_sphere({1.5, -2.25, 30.0}, 17.3, 12, 24);
  const fs::path dir = fresh_temp_dir();
  write_stl(dir / "sphere.stl", sphere);
  write_3mf(dir / "sphere.3mf", sphere);
  write_ply(dir / "sphere.ply", sphere);
  for (const char* name : {"sphere.stl", "sphere.3mf", "sphere.ply"}) {
    SCOPED_TRACE(name);
    const MeshLoadResult loaded = load_mesh(dir / name);
    expect_same_shape(sphere, loaded.mesh, 1e-5);
    const MeshReport report = report_mesh(loaded.mesh);
    EXPECT_TRUE(report.closed);
    EXPECT_EQ(report.components, 1U);
    ASSERT_TRUE(report.volume_mm3.has_value());
    EXPECT_GT(*report.volume_mm3, 0.0);
    EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();
  }
}

TEST(MeshIo, ScaleConvertsToMillimetres) {
  const fs::path path = fresh_temp_dir() / "box.stl";
  write_stl(path, make_box({0, 0, 0}, {0.02, 0.01, 0.005}));
  const auto box = bounding_box(load_mesh(path, parse_length_unit("m")).mesh);
  EXPECT_NEAR(box.sizes().x(), 20.0, 1e-4);
  EXPECT_NEAR(box.sizes().y(), 10.0, 1e-4);
  EXPECT_NEAR(box.sizes().z(), 5.0, 1e-4);
  expect_error<InvalidInput>([&] { (void)load_mesh(path, 0.0); }, "box.stl");
  expect_error<InvalidInput>([&] { (void)load_mesh(path, std::nan("")); }, "box.stl");
}

TEST(MeshIo, ThreeMfPackageHasTheRequiredParts) {
  const fs::path path = fresh_temp_dir() / "box.3mf";
  write_3mf(path, test_box());
  const std::string bytes = read_bytes(path);
  ASSERT_GE(bytes.size(), 4U);
  EXPECT_EQ(bytes.substr(0, 2), "PK");
  for (const char* part : {"[Content_Types].xml", "_rels/.rels", "3D/3dmodel.model"}) {
    EXPECT_NE(bytes.find(part), std::string::npos) << part;
  }
  WarningCapture capture;
  const MeshLoadResult loaded = load_mesh(path);
  expect_same_shape(test_box(), loaded.mesh, 1e-5);
  EXPECT_FALSE(any_contains(loaded.warnings, "unit")) << "our 3MF must declare millimetres";
}

TEST(MeshIo, PlyMeshWithColoursAndComments) {
  const fs::path path = fresh_temp_dir() / "box.ply";
  std::vector<Rgb> colors;
  for (std::size_t i = 0; i < test_box().vertices.size(); ++i) {
    colors.push_back({static_cast<std::uint8_t>(30 * i), 200, static_cast<std::uint8_t>(255 - 30 * i)});
  }
  write_ply(path, test_box(), colors, {"colour scale: -0.5 .. 0.5 mm", "second\nline"});
  const std::string bytes = read_bytes(path);
  const std::size_t end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("comment colour scale: -0.5 .. 0.5 mm"), std::string::npos);
  EXPECT_NE(header.find("comment second line"), std::string::npos);
  EXPECT_NE(header.find("property uchar red"), std::string::npos);
  // First vertex record: 3 floats then 3 colour bytes.
  const std::size_t data = end + std::string("end_header\n").size();
  ASSERT_GE(bytes.size(), data + 15);
  float x = 0;
  std::memcpy(&x, bytes.data() + data, sizeof x);
  EXPECT_NEAR(x, test_box().vertices[0].x(), 1e-5);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[data + 13]), 200);
  expect_same_shape(test_box(), load_mesh(path).mesh, 1e-5);
}

TEST(MeshIo, PointCloudPly) {
  PointCloud cloud;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int i = 0; i < 100; ++i) {
    cloud.points.emplace_back(u(rng), u(rng), u(rng));
    cloud.normals.push_back(Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized());
  }
  const std::vector<Rgb> colors(cloud.size(), Rgb{1, 2, 3});
  const fs::path path = fresh_temp_dir() / "cloud.ply";
  write_point_cloud_ply(path, cloud, colors, {"contact area 3"});
  const std::string bytes = read_bytes(path);
  const std::size_t end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  EXPECT_NE(header.find("element vertex 100"), std::string::npos);
  EXPECT_NE(header.find("property float nx"), std::string::npos);
  EXPECT_NE(header.find("comment contact area 3"), std::string::npos);
  EXPECT_EQ(header.find("element face"), std::string::npos);
  const std::size_t data = end + std::string("end_header\n").size();
  constexpr std::size_t record = 6 * sizeof(float) + 3;
  ASSERT_EQ(bytes.size(), data + record * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    float p[6];
    std::memcpy(p, bytes.data() + data + i * record, sizeof p);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(p[k], cloud.points[i][k], 1e-4);
      EXPECT_NEAR(p[3 + k], cloud.normals[i][k], 1e-6);
    }
    EXPECT_EQ(bytes[data + i * record + 24], 1);
  }
  // A cloud without normals or colours is plain positions.
  PointCloud bare;
  bare.points = cloud.points;
  write_point_cloud_ply(path, bare);
  const std::string plain = read_bytes(path);
  EXPECT_EQ(plain.size(), plain.find("end_header\n") + 11 + 12 * bare.size());
  // Wrong sizes are rejected.
  PointCloud wrong = cloud;
  wrong.normals.pop_back();
  expect_error<InvalidInput>([&] { write_point_cloud_ply(path, wrong); }, "cloud.ply");
  expect_error<InvalidInput>([&] { write_point_cloud_ply(path, cloud, {Rgb{}}); }, "cloud.ply");
}

// ---------------------------------------------------------------------------------------------
// Readers of formats we do not write, from fixtures written here

TEST(MeshIo, AsciiStl) {
  const fs::path dir = fresh_temp_dir();
  write_bytes(dir / "box.stl", ascii_stl(test_box()));
  expect_same_shape(test_box(), load_mesh(dir / "box.stl").mesh, 1e-5);
  // Upper-case keywords, '+' signs, two solids, CRLF line ends.
  write_bytes(dir / "upper.stl",
              "SOLID a\r\nFACET NORMAL 0 0 1\r\nOUTER LOOP\r\nVERTEX 0 0 0\r\nVERTEX +1 0 0\r\nVERTEX 0 1e0 0\r\n"
              "ENDLOOP\r\nENDFACET\r\nENDSOLID a\r\nsolid b\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\n"
              "vertex 1 0 1\nvertex 0 1 1\nendloop\nendfacet\nendsolid b\n");
  const MeshLoadResult upper = load_mesh(dir / "upper.stl");
  EXPECT_EQ(upper.mesh.faces.size(), 2U);
  EXPECT_NEAR(surface_area(upper.mesh), 1.0, 1e-9);
}

TEST(MeshIo, BinaryStlWhoseHeaderStartsWithSolid) {
  const fs::path path = fresh_temp_dir() / "solid_header.stl";
  write_bytes(path, binary_stl(test_box(), "solid exported by some CAD tool"));
  const MeshLoadResult loaded = load_mesh(path);
  expect_same_shape(test_box(), loaded.mesh, 1e-5);
}

TEST(MeshIo, BinaryStlTrailingBytesAreAWarning) {
  const fs::path path = fresh_temp_dir() / "padded.stl";
  write_bytes(path, binary_stl(test_box(), "padded") + std::string(7, '\0'));
  const MeshLoadResult loaded = load_mesh(path);
  expect_same_shape(test_box(), loaded.mesh, 1e-5);
  EXPECT_TRUE(any_contains(loaded.warnings, "ignored 7 bytes"));
}

TEST(MeshIo, ObjWithQuadsSeamsAndMissingMaterial) {
  const fs::path path = fresh_temp_dir() / "box.obj";
  // A unit cube as quads, each face with its own normal and UVs: the corners share the file's `v`
  // lines, so these seams never split a vertex and the cube is closed.
  write_bytes(path,
              "mtllib not_here.mtl\n"
              "o box\n"
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
              "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
              "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n"
              "usemtl material_0\n"
              "f 1/1/1 4/2/1 3/3/1 2/4/1\n"
              "f 5/1/2 6/2/2 7/3/2 8/4/2\n"
              "f 1/1/3 2/2/3 6/3/3 5/4/3\n"
              "f 4/1/4 8/2/4 7/3/4 3/4/4\n"
              "f 1/1/5 5/2/5 8/3/5 4/4/5\n"
              "f 2/1/6 3/2/6 7/3/6 6/4/6\n");
  WarningCapture capture;
  const MeshLoadResult loaded = load_mesh(path, 10.0);
  const MeshReport report = report_mesh(loaded.mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_EQ(report.components, 1U);
  ASSERT_TRUE(report.volume_mm3.has_value());
  EXPECT_NEAR(*report.volume_mm3, 1000.0, 1e-6);
  EXPECT_TRUE(any_contains(loaded.warnings, "not_here.mtl"));
  EXPECT_TRUE(any_contains(capture.messages, "not_here.mtl")) << "warnings are also logged";
}

TEST(MeshIo, ObjWithPresentMaterialHasNoWarning) {
  const fs::path dir = fresh_temp_dir();
  write_bytes(dir / "mat.mtl", "newmtl red\nKd 1 0 0\n");
  write_bytes(dir / "tri.obj", "mtllib mat.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  const MeshLoadResult loaded = load_mesh(dir / "tri.obj");
  EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();
  EXPECT_NEAR(surface_area(loaded.mesh), 0.5, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// OBJ: tipforge's own reader, which keeps the file's vertex identity

/// Unit cube vertices as OBJ `v` lines (1-based: 1..4 bottom counter-clockwise, 5..8 top).
const char* const cube_vertices = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";

/// Expects a closed, outward, one-component unit cube scaled by `scale`.
void expect_unit_cube(const MeshLoadResult& loaded, double scale) {
  const MeshReport report = report_mesh(loaded.mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_EQ(report.components, 1U);
  ASSERT_TRUE(report.volume_mm3.has_value());
  EXPECT_NEAR(*report.volume_mm3, scale * scale * scale, 1e-9);
  EXPECT_NEAR(report.bbox_min.cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR((report.bbox_max - Eigen::Vector3d::Constant(scale)).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(MeshIoObj, NegativeIndicesReferToTheVerticesSoFar) {
  const fs::path dir = fresh_temp_dir();
  // Each face's vertices right before it, referred to relatively; all faces quads.
  const char* corners[6][4] = {{"0 0 0", "0 1 0", "1 1 0", "1 0 0"}, {"0 0 1", "1 0 1", "1 1 1", "0 1 1"},
                               {"0 0 0", "1 0 0", "1 0 1", "0 0 1"}, {"0 1 0", "0 1 1", "1 1 1", "1 1 0"},
                               {"0 0 0", "0 0 1", "0 1 1", "0 1 0"}, {"1 0 0", "1 1 0", "1 1 1", "1 0 1"}};
  std::string text;
  for (const auto& face : corners) {
    for (const char* corner : face) text += std::string("v ") + corner + "\n";
    text += "f -4 -3 -2 -1\n";
  }
  write_bytes(dir / "relative.obj", text);
  const MeshLoadResult relative = load_mesh(dir / "relative.obj");
  // Every face has its own four `v` lines: six separate open squares, never joined by position.
  const MeshReport separate = report_mesh(relative.mesh);
  EXPECT_EQ(separate.components, 6U);
  EXPECT_FALSE(separate.closed);
  EXPECT_NEAR(surface_area(relative.mesh), 6.0, 1e-12);

  // Relative and absolute indices mixed, sharing the eight cube vertices.
  write_bytes(dir / "mixed.obj", std::string(cube_vertices) +
                                     "f -8 -5 -6 -7\nf 5 6 7 8\nf 1 -7 6 -4\nf -5 8 7 3\nf -8 -4 8 -5\nf 2 3 -2 -3\n");
  expect_unit_cube(load_mesh(dir / "mixed.obj", 3.0), 3.0);
}

TEST(MeshIoObj, PolygonsAreFanned) {
  const fs::path path = fresh_temp_dir() / "hexagon.obj";
  std::string text;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < 6; ++i) {
    text += "v " + std::to_string(std::cos(pi * i / 3)) + " " + std::to_string(std::sin(pi * i / 3)) + " 0\n";
  }
  text += "f 1 2 3 4 5 6\n";
  write_bytes(path, text);
  const MeshLoadResult loaded = load_mesh(path);
  const MeshReport report = report_mesh(loaded.mesh);
  EXPECT_EQ(report.triangles, 4U);
  EXPECT_EQ(report.components, 1U);
  EXPECT_EQ(report.boundary_edges, 6U);
  EXPECT_NEAR(surface_area(loaded.mesh), 1.5 * std::sqrt(3.0), 1e-5);
  for (std::size_t f = 0; f < loaded.mesh.faces.size(); ++f) EXPECT_GT(face_area_normal(loaded.mesh, f).z(), 0.0);
}

TEST(MeshIoObj, AllCornerFormsAndIgnoredStatements) {
  const fs::path path = fresh_temp_dir() / "forms.obj";
  // v, v/vt, v//vn and v/vt/vn mixed; w and colour columns, comments, groups, smoothing, CRLF, a
  // byte order mark, a continued line, free-form and unknown statements.
  write_bytes(path,
              "\xEF\xBB\xBF# a cube\r\n"
              "o cube\r\ng side\r\ns 1\r\nusemtl none\r\n"
              "v 0 0 0 1.0\r\nv 1 0 0 0.5 0.5 0.5\r\nv 1 1 0\r\nv 0 1 0\r\n"
              "v +0 0 1\nv 1 0 1e0\nv 1 1 1 # trailing comment\nv 0 1 1\n"
              "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nvn 0 0 -1\n"
              "f 1 4 3 2\n"
              "f 5/1 6/2 7/3 8/1\n"
              "f 1//2 2//2 6//2 5//2\n"
              "f 4/1/1 8/2/1 \\\n 7/3/1 3/1/1\n"
              "f 1 5 8 4\n"
              "f 2/1/1 3/2/2 7 6//1\n"
              "cstype bspline\n"
              "frobnicate 1 2 3\n");
  WarningCapture capture;
  const MeshLoadResult loaded = load_mesh(path, 2.0);
  expect_unit_cube(loaded, 2.0);
  EXPECT_EQ(loaded.degenerate_faces_dropped, 0U);
  EXPECT_TRUE(any_contains(loaded.warnings, "free-form"));
  EXPECT_TRUE(any_contains(loaded.warnings, "line 27 ('frobnicate')"));
}

TEST(MeshIoObj, KeepsTheFilesVertexIdentity) {
  const fs::path path = fresh_temp_dir() / "touching.obj";
  // Two triangles sharing an edge by position but through different `v` lines, then one sharing
  // an edge by index; an unreferenced far vertex; a face referring to vertices defined after it.
  write_bytes(path,
              "f 1 2 3\n"
              "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
              "v 1 0 0\nv 0 1 0\nv 1 1 0\n"
              "v 500 500 500\n"
              "f 4 6 5\n"
              "v 0 0 -1\n"
              "f 2 1 -1\n");
  const MeshLoadResult loaded = load_mesh(path);
  const MeshReport report = report_mesh(loaded.mesh);
  EXPECT_EQ(report.triangles, 3U);
  EXPECT_EQ(report.components, 2U);            // the first and third triangles share vertices 1 and 2
  EXPECT_EQ(report.boundary_edges, 7U);        // 3 + 3 + 3 edges, one of them shared
  EXPECT_LT(report.bbox_max.maxCoeff(), 2.0);  // the unreferenced vertex is dropped
  // The vertices keep the file's order.
  ASSERT_GE(loaded.mesh.vertices.size(), 2U);
  EXPECT_EQ(loaded.mesh.vertices[0], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(loaded.mesh.vertices[1], Eigen::Vector3d(1, 0, 0));
}

TEST(MeshIoObj, DegenerateFacesAreDroppedAndCounted) {
  const fs::path path = fresh_temp_dir() / "degenerate.obj";
  write_bytes(path, std::string(cube_vertices) +
                        "v 1 0 0\nv 2 0 0\n"  // 9: same position as 2; 10: collinear with 1 and 2
                        "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n"
                        "f 1 1 2\n"     // repeated index
                        "f 2 9 3\n"     // distinct indices, same position: zero area
                        "f 1 2 10\n");  // collinear: zero area
  const MeshLoadResult loaded = load_mesh(path);
  EXPECT_EQ(loaded.degenerate_faces_dropped, 3U);
  EXPECT_TRUE(any_contains(loaded.warnings, "degenerate"));
  expect_unit_cube(loaded, 1.0);
  write_bytes(path, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(path); }, "all 1 triangles are degenerate");
}

TEST(MeshIoObj, MissingMaterialFilesAreWarningsOnce) {
  const fs::path dir = fresh_temp_dir();
  write_bytes(dir / "here.mtl", "newmtl red\nKd 1 0 0\n");
  write_bytes(dir / "with space.mtl", "newmtl blue\nKd 0 0 1\n");
  write_bytes(dir / "cube.obj", std::string("mtllib here.mtl gone.mtl\nmtllib gone.mtl\nmtllib with space.mtl\n") +
                                    cube_vertices +
                                    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n");
  WarningCapture capture;
  const MeshLoadResult loaded = load_mesh(dir / "cube.obj");
  expect_unit_cube(loaded, 1.0);
  ASSERT_EQ(loaded.warnings.size(), 1U);
  EXPECT_NE(loaded.warnings[0].find("missing material file gone.mtl (materials ignored)"), std::string::npos);
  EXPECT_NE(loaded.warnings[0].find("cube.obj"), std::string::npos);
  EXPECT_TRUE(any_contains(capture.messages, "gone.mtl"));
}

TEST(MeshIoObj, BadInputNamesFileAndLine) {
  const fs::path dir = fresh_temp_dir();
  const std::string head = "# bad\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";  // faces below start at line 5
  const std::pair<const char*, const char*> cases[] = {
      {"f 1 2 4\n", "refers to vertex 4 but the file defines 3 vertices"},
      {"f 1 2 3\nf 3 2 0\n", "vertex index 0"},
      {"f -1 -2 -4\n", "relative vertex index -4"},
      {"f 1 2\n", "at least 3 vertices"},
      {"f 1 2 x\n", "'x'"},
      {"f 1 2 3/\n", "'3/'"},
      {"f 1 2 3//\n", "'3//'"},
      {"f 1 2 3/1/2/4\n", "'3/1/2/4'"},
      {"f 1 2 3/a\n", "'3/a'"},
      {"f 1 2 99999999999\n", "out of range"},
      {"v 1 2\n", "expected 3 coordinates"},
      {"v 1 2 zero\n", "'zero'"},
      {"v 1 2 nan\n", "NaN or infinite"},
      {"v inf 0 0\n", "NaN or infinite"},
      {"v 1e999 0 0\n", "out of range"},
  };
  for (const auto& [lines, needle] : cases) {
    SCOPED_TRACE(lines);
    write_bytes(dir / "bad.obj", head + "g part\n" + lines);
    const std::size_t line = 6 + std::count(lines, lines + std::strlen(lines), '\n') - 1;
    expect_error<InvalidInput>([&] { (void)load_mesh(dir / "bad.obj"); }, needle);
    expect_error<InvalidInput>([&] { (void)load_mesh(dir / "bad.obj"); },
                               "bad.obj: malformed OBJ at line " + std::to_string(line) + ":");
  }
  // A forward reference that is never defined is reported at its own line.
  write_bytes(dir / "forward.obj", "f 1 2 7\n" + head + "f 1 2 3\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "forward.obj"); }, "forward.obj: malformed OBJ at line 1:");
  // No face at all: the common "no triangles" error.
  write_bytes(dir / "none.obj", head + "l 1 2 3\np 1\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "none.obj"); }, "contains no triangles");
}

TEST(MeshIo, Off) {
  const fs::path path = fresh_temp_dir() / "box.off";
  write_bytes(path,
              "OFF\n# unit cube as quads\n8 6 0\n"
              "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
              "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n");
  const MeshLoadResult loaded = load_mesh(path, 2.0);
  const MeshReport report = report_mesh(loaded.mesh);
  EXPECT_TRUE(report.closed);
  EXPECT_NEAR(std::abs(signed_volume(loaded.mesh)), 8.0, 1e-9);
  EXPECT_NEAR(bounding_box(loaded.mesh).sizes().maxCoeff(), 2.0, 1e-9);
}

TEST(MeshIo, GltfAndGlbApplyNodeTransforms) {
  const fs::path dir = fresh_temp_dir();
  const TriangleMesh sphere = make_sphere({0, 0, 0}, 5.0, 8, 16);
  const Eigen::Vector3d offset(10.0, -4.0, 2.5);
  write_bytes(dir / "sphere.gltf", gltf_parts(sphere, offset, true).json);
  write_bytes(dir / "sphere.glb", glb(sphere, offset));
  TriangleMesh moved = sphere;
  for (auto& v : moved.vertices) v += offset;
  for (const char* name : {"sphere.gltf", "sphere.glb"}) {
    SCOPED_TRACE(name);
    const MeshLoadResult loaded = load_mesh(dir / name);
    expect_same_shape(moved, loaded.mesh, 1e-5);
    EXPECT_TRUE(report_mesh(loaded.mesh).closed);
  }
}

TEST(MeshIo, DegenerateFacesAreDroppedAndCounted) {
  TriangleMesh mesh = test_box();
  const int a = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back({100, 0, 0});
  mesh.vertices.push_back({101, 0, 0});
  mesh.vertices.push_back({102, 0, 0});       // collinear with the two before: zero area
  mesh.faces.push_back({a, a + 1, a + 2});    // zero area
  mesh.faces.push_back({0, 0, 1});            // repeated vertex
  mesh.vertices.push_back(mesh.vertices[3]);  // same position as vertex 3: joined, face repeats a vertex
  mesh.faces.push_back({3, a + 3, 5});
  const fs::path path = fresh_temp_dir() / "degenerate.stl";
  write_stl(path, mesh);
  const MeshLoadResult loaded = load_mesh(path);
  EXPECT_EQ(loaded.degenerate_faces_dropped, 3U);
  expect_same_shape(test_box(), loaded.mesh, 1e-5);
  EXPECT_TRUE(any_contains(loaded.warnings, "degenerate"));
  // Only degenerate faces: an error.
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.faces = {{0, 1, 2}};
  write_stl(path, flat);
  expect_error<InvalidInput>([&] { (void)load_mesh(path); }, "degenerate.stl");
}

TEST(MeshIo, NegativeZeroJoinsWithZero) {
  TriangleMesh box = make_box({0, 0, 0}, {1, 1, 1});
  std::string bytes = binary_stl(box, "signed zeros");
  // Flip the sign bit of every zero coordinate in odd triangles.
  for (std::size_t t = 1; t < box.faces.size(); t += 2) {
    for (std::size_t k = 0; k < 9; ++k) {
      const std::size_t at = 84 + 50 * t + 12 + 4 * k;
      float value = 0;
      std::memcpy(&value, bytes.data() + at, 4);
      if (value == 0.0F) {
        value = -0.0F;
        std::memcpy(bytes.data() + at, &value, 4);
      }
    }
  }
  const fs::path path = fresh_temp_dir() / "zeros.stl";
  write_bytes(path, bytes);
  EXPECT_TRUE(report_mesh(load_mesh(path).mesh).closed);
}

// ---------------------------------------------------------------------------------------------
// Bad input: a typed error naming the file, never a crash

TEST(MeshIoErrors, MissingFileAndFolder) {
  const fs::path dir = fresh_temp_dir();
  expect_error<IoError>([&] { (void)load_mesh(dir / "absent.stl"); }, "absent.stl");
  expect_error<IoError>([&] { (void)load_mesh(dir / "absent.obj"); }, "absent.obj");
  fs::create_directories(dir / "folder.stl");
  expect_error<IoError>([&] { (void)load_mesh(dir / "folder.stl"); }, "folder.stl");
}

TEST(MeshIoErrors, EmptyFiles) {
  const fs::path dir = fresh_temp_dir();
  for (const char* name : {"empty.stl", "empty.obj", "empty.ply", "empty.3mf", "empty.glb"}) {
    write_bytes(dir / name, "");
    expect_error<InvalidInput>([&] { (void)load_mesh(dir / name); }, name);
  }
}

TEST(MeshIoErrors, TruncatedBinaryStl) {
  const fs::path dir = fresh_temp_dir();
  const std::string good = binary_stl(test_box(), "binary");
  write_bytes(dir / "cut.stl", good.substr(0, good.size() - 20));
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "cut.stl"); }, "cut.stl");
  write_bytes(dir / "cut_solid.stl", binary_stl(test_box(), "solid but binary").substr(0, good.size() - 20));
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "cut_solid.stl"); }, "cut_solid.stl");
  write_bytes(dir / "short.stl", good.substr(0, 60));
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "short.stl"); }, "short.stl");
  write_bytes(dir / "liar.stl", binary_stl(test_box(), "binary", 1000));
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "liar.stl"); }, "promises 1000 triangles");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "liar.stl"); }, "liar.stl");
}

TEST(MeshIoErrors, MalformedAsciiStl) {
  const fs::path dir = fresh_temp_dir();
  const std::string good = ascii_stl(test_box());
  write_bytes(dir / "cut.stl", good.substr(0, good.size() / 2));
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "cut.stl"); }, "cut.stl");
  write_bytes(dir / "bad_number.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "bad_number.stl"); }, "line 4");
}

TEST(MeshIoErrors, NoTriangles) {
  const fs::path dir = fresh_temp_dir();
  write_bytes(dir / "zero.stl", binary_stl(TriangleMesh{}, "binary, no triangles"));
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "zero.stl"); }, "zero.stl");
  write_bytes(dir / "zero_ascii.stl", "solid nothing\nendsolid nothing\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "zero_ascii.stl"); }, "zero_ascii.stl");
  write_bytes(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "points.obj"); }, "points.obj");
  write_bytes(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "lines.obj"); }, "lines.obj");
}

TEST(MeshIoErrors, NonFiniteCoordinates) {
  const fs::path dir = fresh_temp_dir();
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::string bytes = binary_stl(test_box(), "binary");
    const std::size_t at = 84 + 50 * 5 + 12 + 4;  // triangle 5, first corner, y
    std::memcpy(bytes.data() + at, &bad, 4);
    write_bytes(dir / "nan.stl", bytes);
    expect_error<InvalidInput>([&] { (void)load_mesh(dir / "nan.stl"); }, "nan.stl");
  }
  write_bytes(dir / "nan_ascii.stl",
              "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\nendloop\n"
              "endfacet\nendsolid x\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "nan_ascii.stl"); }, "nan_ascii.stl");
  write_bytes(dir / "huge_ascii.stl",
              "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e60 0 0\nvertex 0 1 0\nendloop\n"
              "endfacet\nendsolid x\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "huge_ascii.stl"); }, "huge_ascii.stl");
  write_bytes(dir / "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "nan.off"); }, "nan.off");
  // Finite in the file but not after scaling.
  write_stl(dir / "big.stl", make_box({0, 0, 0}, {1e30, 1, 1}));
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "big.stl", 1e300); }, "big.stl");
}

TEST(MeshIoErrors, NotAMesh) {
  const fs::path dir = fresh_temp_dir();
  std::mt19937_64 rng(42);
  const char* words[] = {"apple", "gripper", "solidity", "tip", "finger", "vertex", "loop", "banana"};
  std::string text;
  for (int i = 0; i < 400; ++i) text += std::string(words[rng() % 8]) + (i % 12 == 11 ? "\n" : " ");
  const std::string png =
      std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x10\0\0\0\x10\x08\x02\0\0\0", 29) + std::string(200, '\x42');
  for (const char* name : {"words.txt", "words.stl", "words.obj", "words.ply", "words.off", "words.gltf", "words"}) {
    write_bytes(dir / name, text);
    expect_error<InvalidInput>([&] { (void)load_mesh(dir / name); }, name);
  }
  for (const char* name : {"image.png", "image.stl", "image.obj", "image.3mf", "image.glb"}) {
    write_bytes(dir / name, png);
    expect_error<InvalidInput>([&] { (void)load_mesh(dir / name); }, name);
  }
  write_bytes(dir / "broken.3mf", "PK\x03\x04 this is not really a zip");
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "broken.3mf"); }, "broken.3mf");
  write_bytes(dir / "broken.glb", std::string("glTF\x02\0\0\0\xff\0\0\0", 12));
  expect_error<InvalidInput>([&] { (void)load_mesh(dir / "broken.glb"); }, "broken.glb");
}

// ---------------------------------------------------------------------------------------------
// Writers: validation and atomicity

TEST(MeshIoWriters, FailedWriteKeepsTheEarlierFile) {
  const fs::path dir = fresh_temp_dir();
  write_stl(dir / "part.stl", test_box());
  write_3mf(dir / "part.3mf", test_box());
  write_ply(dir / "part.ply", test_box());
  const std::string stl = read_bytes(dir / "part.stl");
  const std::string three_mf = read_bytes(dir / "part.3mf");
  const std::string ply = read_bytes(dir / "part.ply");

  TriangleMesh nan_mesh = test_box();
  nan_mesh.vertices[2].y() = std::numeric_limits<double>::quiet_NaN();
  TriangleMesh bad_index = test_box();
  bad_index.faces[4][1] = 99;
  TriangleMesh repeated = test_box();
  repeated.faces[0] = {1, 1, 2};
  const TriangleMesh empty;
  for (const TriangleMesh* bad : std::vector<const TriangleMesh*>{&nan_mesh, &bad_index, &empty}) {
    expect_error<InvalidInput>([&] { write_stl(dir / "part.stl", *bad); }, "part.stl");
    expect_error<InvalidInput>([&] { write_3mf(dir / "part.3mf", *bad); }, "part.3mf");
    expect_error<InvalidInput>([&] { write_ply(dir / "part.ply", *bad); }, "part.ply");
  }
  expect_error<InvalidInput>([&] { write_3mf(dir / "part.3mf", repeated); }, "part.3mf");
  expect_error<InvalidInput>([&] { write_ply(dir / "part.ply", test_box(), {Rgb{}, Rgb{}}); }, "part.ply");

  EXPECT_EQ(read_bytes(dir / "part.stl"), stl);
  EXPECT_EQ(read_bytes(dir / "part.3mf"), three_mf);
  EXPECT_EQ(read_bytes(dir / "part.ply"), ply);
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(files, 3U);
}

TEST(MeshIoWriters, UnwritablePathIsAnIoErrorAndLeavesNothing) {
  const fs::path dir = fresh_temp_dir();
  write_bytes(dir / "not_a_folder", "x");
  expect_error<IoError>([&] { write_stl(dir / "not_a_folder" / "part.stl", test_box()); }, "part.stl");
  expect_error<IoError>([&] { write_3mf(dir / "not_a_folder" / "part.3mf", test_box()); }, "part.3mf");
  expect_error<IoError>([&] { write_ply(dir / "not_a_folder" / "part.ply", test_box()); }, "part.ply");
  fs::create_directories(dir / "taken.stl");
  expect_error<IoError>([&] { write_stl(dir / "taken.stl", test_box()); }, "taken.stl");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2U);
}

TEST(MeshIoWriters, WritersCreateMissingFolders) {
  const fs::path path = fresh_temp_dir() / "a" / "b" / "part.3mf";
  write_3mf(path, test_box());
  expect_same_shape(test_box(), load_mesh(path).mesh, 1e-5);
}

// ---------------------------------------------------------------------------------------------
// Real meshes (../shared/data)

TEST(MeshIoRealMeshes, YcbObjectsAreClosedSingleComponentsInMillimetres) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  for (const char* name :
       {"YcbBanana.obj", "YcbMustardBottle.obj", "YcbTomatoSoupCan.obj", "YcbPowerDrill.obj", "YcbGelatinBox.obj"}) {
    SCOPED_TRACE(name);
    WarningCapture capture;
    const MeshLoadResult loaded = load_mesh(data / "objects" / name, parse_length_unit("m"));
    const MeshReport report = report_mesh(loaded.mesh);
    EXPECT_TRUE(report.closed);
    EXPECT_TRUE(report.manifold);
    EXPECT_EQ(report.components, 1U);
    EXPECT_GT(report.triangles, 10000U);
    const Eigen::Vector3d size = report.bbox_max - report.bbox_min;
    EXPECT_GT(size.maxCoeff(), 50.0);  // mm, not m
    EXPECT_LT(size.maxCoeff(), 300.0);
    EXPECT_TRUE(any_contains(loaded.warnings, ".mtl"));
    EXPECT_TRUE(any_contains(capture.messages, ".mtl"));
  }
  const MeshLoadResult mustard = load_mesh(data / "objects" / "YcbMustardBottle.obj", 1000.0);
  const Eigen::Vector3d size = bounding_box(mustard.mesh).sizes();
  EXPECT_NEAR(size.x(), 96.0, 2.0);
  EXPECT_NEAR(size.y(), 58.0, 2.0);
  EXPECT_NEAR(size.z(), 192.0, 2.0);
}

TEST(MeshIoRealMeshes, BunnyIsOpenTeapotHasNineteenParts) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  const MeshReport bunny = report_mesh(load_mesh(data / "objects" / "stanford-bunny.obj", 1000.0).mesh);
  EXPECT_FALSE(bunny.closed);
  EXPECT_GT(bunny.boundary_edges, 0U);
  EXPECT_GT(bunny.triangles, 60000U);
  const MeshReport teapot = report_mesh(load_mesh(data / "objects" / "teapot.obj", 10.0).mesh);
  EXPECT_FALSE(teapot.closed);
  EXPECT_GT(teapot.boundary_edges, 0U);
  // The file's 19 parts are patches that touch along seams with repeated `v` lines; the OBJ reader
  // keeps the file's vertex identity, so they stay 19 edge-connected components (joining by position
  // would merge them into 4).
  EXPECT_EQ(teapot.components, 19U);
  const Eigen::Vector3d teapot_size = teapot.bbox_max - teapot.bbox_min;
  EXPECT_NEAR(teapot_size.maxCoeff(), 64.0, 2.0);  // "about 6.4 wide", scaled by 10
  const MeshReport fandisk = report_mesh(load_mesh(data / "objects" / "fandisk.obj", 10.0).mesh);
  EXPECT_TRUE(fandisk.closed);
}

TEST(MeshIoRealMeshes, BaxterStlsInMetres) {
  TIPFORGE_REQUIRE_SHARED_DATA(data);
  for (const char* name : {"basic_soft_tip.STL", "basic_hard_tip.STL", "paddle_tip.STL", "half_round_tip.STL",
                           "standard_narrow.STL", "extended_narrow.STL", "standard_wide.STL"}) {
    SCOPED_TRACE(name);
    const MeshLoadResult loaded = load_mesh(data / "baxter" / name, 1000.0);
    const Eigen::Vector3d size = bounding_box(loaded.mesh).sizes();
    EXPECT_GT(size.maxCoeff(), 10.0);
    EXPECT_LT(size.maxCoeff(), 200.0);
  }
  const auto tip = bounding_box(load_mesh(data / "baxter" / "basic_soft_tip.STL", 1000.0).mesh);
  EXPECT_NEAR(tip.min().z(), -33.0, 2.0);
  EXPECT_NEAR(tip.max().z(), 3.0, 2.0);
}

}  // namespace
}  // namespace tipforge
