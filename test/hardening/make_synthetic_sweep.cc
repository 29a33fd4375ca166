// make_synthetic_sweep DIR VALUES [REPETITIONS] [PARAMETERS]: writes a sweep output of
// VALUES x REPETITIONS runs (see synthetic_sweep.h) to DIR/out, for measuring `adtbench merge`:
//   /usr/bin/time -v adtbench merge DIR/out --out DIR/merged
// make_synthetic_sweep --merge SWEEP_OUT MERGED: the merge alone (`adtbench merge` also writes
// report.html from the merged files), for /usr/bin/time -v.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "bench/sweep.h"
#include "test/hardening/synthetic_sweep.h"

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--merge") {
    try {
      return adt::bench::CommandMerge({argv[2]}, argv[3]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "make_synthetic_sweep: %s\n", e.what());
      return 2;
    }
  }
  if (argc < 3) {
    std::fprintf(stderr, "usage: make_synthetic_sweep DIR VALUES [REPETITIONS] [PARAMETERS]\n");
    return 2;
  }
  adt::test::SyntheticSweepOptions o;
  o.values = std::strtoull(argv[2], nullptr, 10);
  if (argc > 3) o.repetitions = std::atoi(argv[3]);
  if (argc > 4) o.parameters = std::atoi(argv[4]);
  try {
    std::printf("%s\n", adt::test::WriteSyntheticSweep(argv[1], o).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_synthetic_sweep: %s\n", e.what());
    return 1;
  }
  return 0;
}
