// libFuzzer target: bytes -> a sweep file -> adt::bench::LoadSweepFile (which takes a path, so the
// bytes go to a scratch file beside a small base scenario `base.yaml`), then every run's overrides
// (RunOverrides) on the base scenario, as `adtbench sweep` does before any run starts. Bad input may
// only throw InputError; a sweep that expands to more runs than fit in memory is a finding too
// (libFuzzer's -rss_limit_mb / -malloc_limit_mb catch it).
#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/scenario.h"
#include "bench/sweep.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static const char kBase[] = "name: base\nduration_sec: 10\noutput: {plots: false}\n";
  adt::fuzz::WriteScratch("base.yaml", kBase, sizeof(kBase) - 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = adt::fuzz::WriteScratch("sweep.yaml", data, size);
  adt::fuzz::ExpectOnlyInputError("sweep_fuzzer", [&] {
    const adt::bench::Sweep sweep = adt::bench::LoadSweepFile(path);
    // Loading every run's scenario is what RunSweep does up front; cap it so one input stays fast.
    std::size_t checked = 0;
    for (const auto& run : sweep.runs) {
      if (++checked > 16) break;
      try {
        (void)adt::bench::LoadScenarioFile(sweep.base_path, adt::bench::RunOverrides(sweep, run));
      } catch (const adt::InputError&) {
        // a bad combination is that run's recorded failure, not a crash
      }
    }
  });
  return 0;
}
