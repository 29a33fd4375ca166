// libFuzzer target: bytes -> adt::io::ParseUbx (a u-blox UBX binary log). Bad input may only throw InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_common.h"
#include "io/ubx.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  adt::fuzz::ExpectOnlyInputError("ubx_fuzzer", [&] { (void)adt::io::ParseUbx(bytes, "fuzz.ubx"); });
  return 0;
}
