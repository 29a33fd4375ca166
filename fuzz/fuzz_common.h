// Shared helpers of the libFuzzer targets: a per-process scratch file (the readers under test take
// paths) and the one rule every target enforces: bad bytes may only ever produce adt::InputError.
// Anything else that escapes (another exception, a crash, a sanitizer report) is a bug; the target
// turns a foreign exception into an abort so libFuzzer saves the input.
//
//   extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
//     adt::fuzz::ExpectOnlyInputError("gnss_csv", [&] { ... });
//     return 0;
//   }
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace adt::fuzz {

// A scratch directory unique to this process (libFuzzer -jobs/-workers run several processes).
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("adt-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string WriteScratch(const std::string& name, const void* data, std::size_t size) {
  const std::string path = (ScratchDir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();  // a harness failure, not a finding; abort so it is not silently ignored
  }
  return path;
}

// Runs `body`; InputError is the documented answer to bad input and is swallowed. Every other
// exception aborts with its message (libFuzzer then writes crash-<sha1> with the input).
template <class F>
void ExpectOnlyInputError(const char* target, F&& body) {
  try {
    body();
  } catch (const adt::InputError&) {
    // expected
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: unexpected exception (not adt::InputError): %s\n", target, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s: unexpected non-std exception\n", target);
    std::abort();
  }
}

// A property violation found on a well-formed input (e.g. a round trip that does not reproduce).
[[noreturn]] inline void PropertyFailed(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s: property violated: %s\n", target, what.c_str());
  std::abort();
}

}  // namespace adt::fuzz
