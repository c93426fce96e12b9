// libFuzzer target: tipforge's STL reader (binary and ASCII).
#include "fuzz_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tipforge;
  return fuzz::expect_typed_errors([&] {
    const io_detail::TriangleSoup soup = io_detail::parse_stl(fuzz::fuzz_path(), fuzz::as_text(data, size));
    (void)io_detail::finish_mesh(fuzz::fuzz_path(), soup, 1.0);
  });
}
