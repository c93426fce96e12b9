// libFuzzer target: tipforge's PLY reader (meshes and the contact-area point clouds).
#include "fuzz_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tipforge;
  return fuzz::expect_typed_errors([&] {
    io_detail::PlyData ply = io_detail::parse_ply(fuzz::fuzz_path(), fuzz::as_text(data, size));
    io_detail::TriangleSoup soup;
    for (const auto& face : ply.faces) {
      for (const int v : face) {
        for (int k = 0; k < 3; ++k)
          soup.xyz.push_back(static_cast<float>(ply.positions.at(static_cast<std::size_t>(v))[k]));
      }
    }
    if (!ply.normals.empty() && ply.normals.size() != ply.positions.size()) __builtin_trap();
    if (soup.triangles() > 0) (void)io_detail::finish_mesh(fuzz::fuzz_path(), soup, 1.0);
  });
}
