// libFuzzer target: the plan.json reader (read_plan_json), and writing what it read back to text.
#include "fuzz_stage_file.hpp"
#include "tipforge/plan/plan_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tipforge;
  return fuzz::expect_typed_errors([&] {
    const PlanFile file = read_plan_json(fuzz::stage_file_input("plan.json", data, size));
    if (file.pairs.empty()) __builtin_trap();  // the reader always reads the top-level pair
    (void)plan_json_text(file);
  });
}
