// Regression tests of issue 17 for the mesh and point-cloud readers: each hostile or careless
// file is generated here (no committed fixtures), and must give a clear InvalidInput naming the
// file and what is wrong, never a crash, a hang or a silently wrong mesh.

#include "expect_error.hpp"
#include "tipforge/core/errors.hpp"
#include "tipforge/io/mesh_io.hpp"
#include "tipforge/io/point_cloud_io.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>

#include <sys/stat.h>

namespace tipforge {
namespace {
namespace fs = std::filesystem;
using ::tipforge::testing::fresh_temp_dir;

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <typename T>
void put(std::string& out, T value) {
  char raw[sizeof value];
  std::memcpy(raw, &value, sizeof value);
  out.append(raw, sizeof value);
}

/// Runs `f`, expecting an InvalidInput or IoError whose message holds every needle.
template <typename E = InvalidInput>
void expect_error(const std::function<void()>& f, std::initializer_list<std::string> needles) {
  EXPECT_TRUE(testing::throws_naming<E>(f, "the expected error type", needles));
}

/// A float whose first little-endian byte is 0x0a (the byte assimp skipped after end_header).
float float_starting_with_newline() {
  std::uint32_t bits = 0x3f80000a;  // 1.0000012
  float value = 0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

TriangleMesh tetrahedron(double x0) {
  TriangleMesh mesh;
  mesh.vertices = {{x0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

// Issue 17, seeds 0/22/39 of the bundled example: an area PLY whose binary body starts with 0x0a.
TEST(HostileInput, AreaPlyWhoseBodyStartsWithANewlineByte) {
  const fs::path path = fresh_temp_dir() / "area_01.ply";
  PointCloud cloud;
  const float first = float_starting_with_newline();
  for (int i = 0; i < 40; ++i) {
    cloud.points.emplace_back(i == 0 ? first : 0.25 * i, -0.5 * i, 1.0 + i);
    cloud.normals.emplace_back(0, 0, 1);
  }
  write_point_cloud_ply(path, cloud, {}, {"contact area 1"});
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t body = bytes.find("end_header\n") + 11;
  ASSERT_EQ(bytes[body], '\x0a');

  const PointCloud back = load_point_cloud(path);
  ASSERT_EQ(back.points.size(), cloud.points.size());
  ASSERT_EQ(back.normals.size(), cloud.normals.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    EXPECT_EQ(static_cast<float>(back.points[i].x()), static_cast<float>(cloud.points[i].x())) << i;
    EXPECT_EQ(static_cast<float>(back.points[i].z()), static_cast<float>(cloud.points[i].z())) << i;
  }
  EXPECT_EQ(static_cast<float>(back.points[0].x()), first);
}

TEST(HostileInput, MeshPlyWhoseBodyStartsWithANewlineByte) {
  const fs::path path = fresh_temp_dir() / "tet.ply";
  write_ply(path, tetrahedron(float_starting_with_newline()));
  const MeshLoadResult loaded = load_mesh(path);
  EXPECT_EQ(loaded.mesh.faces.size(), 4u);
  ASSERT_EQ(loaded.mesh.vertices.size(), 4u);
  EXPECT_EQ(static_cast<float>(loaded.mesh.vertices[0].x()), float_starting_with_newline());
}

std::string ascii_ply_header(int vertices, int faces) {
  return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

const char* const tet_vertices = "0 0 0\n2 0 0\n0 2 0\n0 0 2\n";
const char* const tet_faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

TEST(HostileInput, AsciiPlyWithMoreOrFewerElementsThanPromised) {
  const fs::path dir = fresh_temp_dir();
  write_bytes(dir / "ok.ply", ascii_ply_header(4, 4) + tet_vertices + tet_faces);
  EXPECT_EQ(load_mesh(dir / "ok.ply").mesh.faces.size(), 4u);
  // Header promises fewer faces than follow (assimp asserted on this).
  write_bytes(dir / "more.ply", ascii_ply_header(4, 2) + tet_vertices + tet_faces);
  expect_error([&] { (void)load_mesh(dir / "more.ply"); }, {"more.ply", "fewer elements than the file holds"});
  // Fewer vertices than promised: the faces would be read as vertices.
  write_bytes(dir / "fewer.ply", ascii_ply_header(4, 6) + tet_vertices + tet_faces);
  expect_error([&] { (void)load_mesh(dir / "fewer.ply"); }, {"fewer.ply", "'face' element 4 of 6", "more elements"});
  // A header and no data (assimp hung on this).
  write_bytes(dir / "nodata.ply", ascii_ply_header(4, 4));
  expect_error([&] { (void)load_mesh(dir / "nodata.ply"); }, {"nodata.ply", "'vertex' elements", "0 bytes"});
  // No end_header at all.
  write_bytes(dir / "noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  expect_error([&] { (void)load_mesh(dir / "noend.ply"); }, {"noend.ply", "end_header"});
}

TEST(HostileInput, BinaryPlyWhoseHeaderPromisesMoreOrFewerVertices) {
  const fs::path dir = fresh_temp_dir();
  write_ply(dir / "tet.ply", tetrahedron(0));
  std::ifstream in(dir / "tet.ply", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // 1M vertices promised, 4 present (assimp loaded 3 vertices and 4 triangles, exit 0).
  std::string huge = bytes;
  huge.replace(huge.find("element vertex 4"), 16, "element vertex 1000000");
  write_bytes(dir / "huge.ply", huge);
  expect_error([&] { (void)load_mesh(dir / "huge.ply"); }, {"huge.ply", "1000000 'vertex' elements"});
  // Trailing bytes after the last face.
  write_bytes(dir / "trailing.ply", bytes + std::string(13, '\0'));
  expect_error([&] { (void)load_mesh(dir / "trailing.ply"); }, {"trailing.ply", "13 bytes of data follow"});
  // Truncated inside the faces.
  write_bytes(dir / "short.ply", bytes.substr(0, bytes.size() - 3));
  expect_error([&] { (void)load_mesh(dir / "short.ply"); }, {"short.ply", "'face' element"});
}

TEST(HostileInput, PlyFaceIndexOutOfRangeAndBigEndianBodies) {
  const fs::path dir = fresh_temp_dir();
  write_bytes(dir / "index.ply", ascii_ply_header(4, 4) + tet_vertices + "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 9\n");
  expect_error([&] { (void)load_mesh(dir / "index.ply"); }, {"index.ply", "vertex 9", "4 vertices"});
  write_bytes(dir / "two.ply", ascii_ply_header(4, 1) + tet_vertices + "2 0 1\n");
  expect_error([&] { (void)load_mesh(dir / "two.ply"); }, {"two.ply", "face 0 has 2 vertices"});
  write_bytes(dir / "word.ply", ascii_ply_header(4, 4) + "0 0 zero\n" + tet_vertices + tet_faces);
  expect_error([&] { (void)load_mesh(dir / "word.ply"); }, {"word.ply", "line 10", "'zero' is not a number"});

  // Big-endian: same tetrahedron as the ASCII one.
  std::string be =
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nelement face 4\nproperty list uchar uint vertex_indices\nend_header\n";
  auto put_be = [&](auto value) {
    char raw[sizeof value];
    std::memcpy(raw, &value, sizeof value);
    for (std::size_t i = sizeof value; i-- > 0;) be.push_back(raw[i]);
  };
  const double xyz[4][3] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}};
  for (const auto& v : xyz) {
    for (const double c : v) put_be(c);
  }
  const std::uint32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& f : faces) {
    be.push_back(3);
    for (const std::uint32_t i : f) put_be(i);
  }
  write_bytes(dir / "be.ply", be);
  const TriangleMesh mesh = load_mesh(dir / "be.ply").mesh;
  ASSERT_EQ(mesh.faces.size(), 4u);
  ASSERT_EQ(mesh.vertices.size(), 4u);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : mesh.vertices) sum += v;
  EXPECT_DOUBLE_EQ(sum.x(), 2.0);  // swapped bytes would give tiny or huge values
  EXPECT_DOUBLE_EQ(sum.y(), 2.0);
  EXPECT_DOUBLE_EQ(sum.z(), 2.0);
}

TEST(HostileInput, OffCountsAndIndicesAreChecked) {
  const fs::path dir = fresh_temp_dir();
  const std::string vertices = "0 0 0\n2 0 0\n0 2 0\n0 0 2\n";
  write_bytes(dir / "ok.off", "OFF\n4 4 0\n" + vertices + tet_faces);
  EXPECT_EQ(load_mesh(dir / "ok.off").mesh.faces.size(), 4u);
  write_bytes(dir / "ok_inline.off",
              "COFF 4 4 6\n0 0 0 255 0 0 255\n2 0 0 1 1 1 1\n0 2 0 0 0 0 0\n0 0 2 1 1 1 1\n" + std::string(tet_faces));
  EXPECT_EQ(load_mesh(dir / "ok_inline.off").mesh.faces.size(), 4u);
  // An index past the end (assimp clamped it and invented a triangle).
  write_bytes(dir / "index.off", "OFF\n4 4 0\n" + vertices + "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 4\n");
  expect_error([&] { (void)load_mesh(dir / "index.off"); }, {"index.off", "line 10", "face 3", "'4'", "4 vertices"});
  expect_error(
      [&] {
        write_bytes(dir / "neg.off", "OFF\n4 1 0\n" + vertices + "3 0 -1 2\n");
        (void)load_mesh(dir / "neg.off");
      },
      {"neg.off", "'-1'"});
  write_bytes(dir / "huge.off", "OFF\n1000000 4 0\n" + vertices + tet_faces);
  expect_error([&] { (void)load_mesh(dir / "huge.off"); }, {"huge.off", "promises 1000000 vertices"});
  write_bytes(dir / "more.off", "OFF\n4 3 0\n" + vertices + tet_faces);
  expect_error([&] { (void)load_mesh(dir / "more.off"); }, {"more.off", "more data after the 3 faces"});
  write_bytes(dir / "nodata.off", "OFF\n4 4 0\n");
  expect_error([&] { (void)load_mesh(dir / "nodata.off"); }, {"nodata.off", "only 0 lines follow"});
  write_bytes(dir / "binary.off", "OFF BINARY\n");
  expect_error([&] { (void)load_mesh(dir / "binary.off"); }, {"binary.off", "binary OFF"});
}

/// A zip whose central directory declares each entry's sizes as given (the data present is
/// `packed` zero bytes): what libzip and assimp see of a zip bomb without building one.
std::string zip_declaring(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& packed_and_size) {
  std::string local;
  std::string central;
  std::uint16_t count = 0;
  for (const auto& [packed, size] : packed_and_size) {
    const std::string name = "3D/part" + std::to_string(count++) + ".model";
    const auto offset = static_cast<std::uint32_t>(local.size());
    auto common = [&](std::string& out) {
      put<std::uint16_t>(out, 20);  // version needed
      put<std::uint16_t>(out, 0);   // flags
      put<std::uint16_t>(out, 8);   // deflate
      put<std::uint32_t>(out, 0);   // time, date
      put<std::uint32_t>(out, 0);   // crc
      put<std::uint32_t>(out, packed);
      put<std::uint32_t>(out, size);
      put<std::uint16_t>(out, static_cast<std::uint16_t>(name.size()));
      put<std::uint16_t>(out, 0);  // extra
    };
    put<std::uint32_t>(local, 0x04034b50);
    common(local);
    local += name;
    local.append(packed, '\0');
    put<std::uint32_t>(central, 0x02014b50);
    put<std::uint16_t>(central, 20);  // version made by
    common(central);
    put<std::uint16_t>(central, 0);  // comment
    put<std::uint16_t>(central, 0);  // disk
    put<std::uint16_t>(central, 0);  // internal attributes
    put<std::uint32_t>(central, 0);  // external attributes
    put<std::uint32_t>(central, offset);
    central += name;
  }
  std::string zip = local + central;
  put<std::uint32_t>(zip, 0x06054b50);
  put<std::uint16_t>(zip, 0);
  put<std::uint16_t>(zip, 0);
  put<std::uint16_t>(zip, count);
  put<std::uint16_t>(zip, count);
  put<std::uint32_t>(zip, static_cast<std::uint32_t>(central.size()));
  put<std::uint32_t>(zip, static_cast<std::uint32_t>(local.size()));
  put<std::uint16_t>(zip, 0);
  return zip;
}

TEST(HostileInput, ThreeMfZipBombsAreRefusedBeforeUnpacking) {
  const fs::path dir = fresh_temp_dir();
  // 2 KB unpacking to 2 GiB: over the ratio limit.
  write_bytes(dir / "bomb.3mf", zip_declaring({{2048, 2147483648u}}));
  expect_error([&] { (void)load_mesh(dir / "bomb.3mf"); }, {"bomb.3mf", "3D/part0.model", "ratio", "zip bomb"});
  // Within the ratio (3 MiB to 280 MiB, 93:1) but over the total.
  write_bytes(dir / "big.3mf", zip_declaring({{3u << 20, 280u << 20}}));
  expect_error([&] { (void)load_mesh(dir / "big.3mf"); }, {"big.3mf", "256 MiB"});
  write_bytes(dir / "notzip.3mf", "<model/>");
  expect_error([&] { (void)load_mesh(dir / "notzip.3mf"); }, {"notzip.3mf", "not a zip archive"});
  // A package tipforge wrote itself still loads.
  write_3mf(dir / "tet.3mf", tetrahedron(0));
  EXPECT_EQ(load_mesh(dir / "tet.3mf").mesh.faces.size(), 4u);
}

TEST(HostileInput, DeeplyNestedGltfIsRefusedBeforeAssimp) {
  const fs::path dir = fresh_temp_dir();
  const std::size_t depth = 200000;
  write_bytes(dir / "deep.gltf", std::string(depth, '[') + std::string(depth, ']'));
  expect_error([&] { (void)load_mesh(dir / "deep.gltf"); }, {"deep.gltf", "deeper than the limit of 64"});
  // Brackets inside strings do not count.
  write_bytes(dir / "strings.gltf", "{\"asset\": {\"version\": \"2.0\", \"x\": \"" + std::string(1000, '[') + "\"}}");
  expect_error([&] { (void)load_mesh(dir / "strings.gltf"); }, {"strings.gltf"});
  // A buffer that names a device or promises more than its file holds.
  write_bytes(dir / "dev.gltf",
              R"({"asset":{"version":"2.0"},"buffers":[{"uri":"/dev/zero","byteLength":100000000}]})");
  expect_error([&] { (void)load_mesh(dir / "dev.gltf"); }, {"dev.gltf", "buffers[0].uri", "not a regular file"});
  write_bytes(dir / "data.bin", std::string(12, '\0'));
  write_bytes(dir / "short.gltf", R"({"asset":{"version":"2.0"},"buffers":[{"uri":"data.bin","byteLength":4000}]})");
  expect_error([&] { (void)load_mesh(dir / "short.gltf"); }, {"short.gltf", "holds 12 bytes"});
}

TEST(HostileInput, FifoAndDevicesAreNotRead) {
  const fs::path dir = fresh_temp_dir();
  ASSERT_EQ(::mkfifo((dir / "pipe.ply").c_str(), 0600), 0);
  expect_error<IoError>([&] { (void)load_mesh(dir / "pipe.ply"); }, {"pipe.ply", "not a regular file"});
  expect_error<IoError>([&] { (void)load_point_cloud(dir / "pipe.ply"); }, {"pipe.ply", "not a regular file"});
  expect_error<IoError>([&] { (void)load_point_cloud("/dev/zero"); }, {"/dev/zero", "not a regular file"});
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

// Issue 17: tip_*.3mf differed between identical runs (vertex order of the boolean, entry times).
TEST(HostileInput, ThreeMfBytesDependOnTheGeometryOnly) {
  const fs::path dir = fresh_temp_dir();
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {3, 3, 3}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {1, 4, 2}};
  // The same mesh with vertices permuted, faces reordered and their corners rotated.
  TriangleMesh shuffled;
  const int perm[5] = {3, 0, 4, 1, 2};  // old index i becomes perm[i]
  shuffled.vertices.resize(5);
  for (int i = 0; i < 5; ++i)
    shuffled.vertices[static_cast<std::size_t>(perm[i])] = mesh.vertices[static_cast<std::size_t>(i)];
  for (auto it = mesh.faces.rbegin(); it != mesh.faces.rend(); ++it) {
    shuffled.faces.push_back({perm[(*it)[1]], perm[(*it)[2]], perm[(*it)[0]]});
  }
  write_3mf(dir / "a.3mf", mesh);
  write_3mf(dir / "b.3mf", shuffled);
  const std::string a = file_bytes(dir / "a.3mf");
  EXPECT_EQ(a, file_bytes(dir / "b.3mf"));
  // The entry's DOS date (local header bytes 12–13) is fixed in 2000, not today's.
  ASSERT_GT(a.size(), 14u);
  const unsigned date = static_cast<unsigned char>(a[12]) | (static_cast<unsigned char>(a[13]) << 8);
  EXPECT_EQ(1980 + (date >> 9), 2000u);
  // The orientation survives: the closed tetrahedron part keeps its positive volume.
  TriangleMesh back = load_mesh(dir / "b.3mf").mesh;
  ASSERT_EQ(back.faces.size(), 5u);
  back.faces.erase(std::remove_if(back.faces.begin(), back.faces.end(),
                                  [&](const std::array<int, 3>& f) {
                                    for (const int v : f)
                                      if (back.vertices[static_cast<std::size_t>(v)].x() == 3.0) return true;
                                    return false;
                                  }),
                   back.faces.end());
  TriangleMesh tet = mesh;
  tet.faces.pop_back();
  EXPECT_NEAR(signed_volume(back), signed_volume(tet), 1e-9);
  EXPECT_GT(std::abs(signed_volume(tet)), 1.0);
}

}  // namespace
}  // namespace tipforge
