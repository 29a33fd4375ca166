// libFuzzer target: bytes -> adt::io::ParseRtklibPos (an RTKLIB .pos solution file). Bad input may only throw InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_common.h"
#include "io/rtklib_pos.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  adt::fuzz::ExpectOnlyInputError("rtklib_pos_fuzzer", [&] { (void)adt::io::ParseRtklibPos(bytes, "fuzz.rtklib_pos"); });
  return 0;
}
