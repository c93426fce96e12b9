// Stand-in for libFuzzer's driver in ordinary (gcc, uninstrumented) builds: runs a fuzz target on
// every file of the corpus folders given, and on deterministic variants of each small file (every
// prefix, and each byte set to 0x00, 0xff and '\n'), so that the corpus is a regression test in
// every CI run. The real fuzzing needs clang: -DTIPFORGE_BUILD_FUZZERS=ON (docs/contributing.md).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

constexpr std::size_t variant_limit = 4096;  // files up to this size also get their variants

std::size_t run(const std::string& bytes) {
  (void)LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 1;
}

std::size_t run_with_variants(const std::string& bytes) {
  std::size_t runs = run(bytes);
  if (bytes.size() > variant_limit) return runs;
  for (std::size_t n = 0; n < bytes.size(); ++n) runs += run(bytes.substr(0, n));
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (const char c : {'\0', '\xff', '\n'}) {
      if (bytes[i] == c) continue;
      std::string variant = bytes;
      variant[i] = c;
      runs += run(variant);
    }
  }
  return runs;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t files = 0;
  std::size_t runs = 0;
  for (int a = 1; a < argc; ++a) {
    std::vector<std::filesystem::path> inputs;
    if (std::filesystem::is_directory(argv[a])) {
      for (const auto& entry : std::filesystem::directory_iterator(argv[a])) {
        if (entry.is_regular_file()) inputs.push_back(entry.path());
      }
    } else {
      inputs.emplace_back(argv[a]);
    }
    std::sort(inputs.begin(), inputs.end());
    for (const auto& path : inputs) {
      std::ifstream in(path, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      runs += run_with_variants(bytes);
      ++files;
    }
  }
  if (files == 0) {
    std::fprintf(stderr, "replay: no corpus file found\n");
    return 1;
  }
  std::printf("replay: %zu corpus files, %zu runs, no crash\n", files, runs);
  return 0;
}
