// Bad user input (YAML, CLI arguments, CSV files) is reported with an InputError whose message is
// one sentence naming what is wrong and where ("scenarios/x.yaml:12:5: gnss.clas.sigma_m: must
// be > 0, got -1"). `main` turns it into exit code 2. Other failures (a physics blow-up, an
// unwritable directory) are RunError, exit code 1. Broken invariants abort (ADT_CHECK).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace adt {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void CheckFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "adtbench: internal error: %s failed at %s:%d\n", condition, file, line);
  std::abort();
}

}  // namespace adt

#define ADT_CHECK(condition) \
  ((condition) ? static_cast<void>(0) : ::adt::CheckFailed(#condition, __FILE__, __LINE__))
