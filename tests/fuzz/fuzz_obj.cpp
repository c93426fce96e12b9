// libFuzzer target: tipforge's Wavefront OBJ reader.
#include "fuzz_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tipforge;
  return fuzz::expect_typed_errors([&] {
    io_detail::IndexedTriangles mesh = io_detail::parse_obj(fuzz::fuzz_path(), fuzz::as_text(data, size));
    (void)io_detail::finish_indexed_mesh(fuzz::fuzz_path(), std::move(mesh), 1.0);
  });
}
