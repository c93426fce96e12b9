// libFuzzer target: the design.json reader of stage_files (load_design), as fit, solid, plan, check and
// the report use it.
#include "fuzz_stage_file.hpp"
#include "tipforge/stage_files/design_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tipforge;
  return fuzz::expect_typed_errors([&] {
    const auto file = load_design(fuzz::stage_file_input("design.json", data, size));
    if (file.tips.empty()) __builtin_trap();  // the reader promises at least one tip
    for (const auto& tip : file.tips) (void)tip.surface.height_at(0.0, 0.0);
  });
}
