// libFuzzer target: bytes -> adt::io::ParseNmea (an NMEA 0183 log). Bad input may only throw InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_common.h"
#include "io/nmea.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  adt::fuzz::ExpectOnlyInputError("nmea_fuzzer", [&] { (void)adt::io::ParseNmea(bytes, "fuzz.nmea"); });
  return 0;
}
