// libFuzzer target: bytes -> adt::bench::LoadScenarioText. Bad input may only throw InputError.
// On an accepted scenario it also checks the replay promise of resolved_scenario.yaml: the
// resolved text reloads, and resolving the reloaded scenario gives the same text byte for byte.
#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/scenario.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  adt::fuzz::ExpectOnlyInputError("scenario_fuzzer", [&] {
    const adt::bench::Scenario scenario = adt::bench::LoadScenarioText(text, "fuzz.yaml");
    const std::string resolved = adt::bench::ResolvedScenarioYaml(scenario);
    adt::bench::Scenario again;
    try {
      again = adt::bench::LoadScenarioText(resolved, "resolved.yaml");
    } catch (const adt::InputError& e) {
      adt::fuzz::PropertyFailed("scenario_fuzzer", std::string("resolved scenario does not reload: ") + e.what());
    }
    if (adt::bench::ResolvedScenarioYaml(again) != resolved) {
      adt::fuzz::PropertyFailed("scenario_fuzzer", "resolved scenario does not reproduce itself");
    }
  });
  return 0;
}
