// libFuzzer target: the `--set key.path=value` layer (ApplyOverride) on top of a fixed base
// scenario. Input = one override per line. Bad input may only throw InputError.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bench/scenario.h"
#include "fuzz/fuzz_common.h"

namespace {
constexpr const char* kBase =
    "name: base\nduration_sec: 10\nroute: {kind: figure8, speed_mps: 2.78}\noutput: {plots: false}\n";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> overrides;
  std::string line;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      overrides.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  if (!line.empty()) overrides.push_back(line);
  if (overrides.size() > 64) return 0;  // keep each input cheap; longer lists add nothing new
  adt::fuzz::ExpectOnlyInputError("override_fuzzer",
                                  [&] { (void)adt::bench::LoadScenarioText(kBase, "base.yaml", overrides); });
  return 0;
}
