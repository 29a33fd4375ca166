// libFuzzer target: bytes -> a scratch file -> adt::io::ReadGnssCsv and ReadGnssErrorCsv (the
// readers take paths). Bad input may only throw InputError. On an accepted gnss.csv it also
// checks the bit-exact round trip the format promises: write(read(x)) re-read and re-written
// gives the same bytes.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/fuzz_common.h"
#include "io/gnss_csv.h"

namespace {
std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Rewrite(const std::vector<adt::GnssEpoch>& epochs, const std::string& path) {
  adt::io::GnssCsvWriter writer(path);
  for (const auto& e : epochs) writer.Write(e);
  writer.Commit();
  return Slurp(path);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = adt::fuzz::WriteScratch("gnss.csv", data, size);
  adt::fuzz::ExpectOnlyInputError("gnss_csv_fuzzer", [&] {
    const std::vector<adt::GnssEpoch> epochs = adt::io::ReadGnssCsv(path);
    const std::string once_path = (adt::fuzz::ScratchDir() / "once.csv").string();
    const std::string once = Rewrite(epochs, once_path);
    std::vector<adt::GnssEpoch> back;
    try {
      back = adt::io::ReadGnssCsv(once_path);
    } catch (const adt::InputError& e) {
      adt::fuzz::PropertyFailed("gnss_csv_fuzzer", std::string("written gnss.csv does not re-read: ") + e.what());
    }
    if (back.size() != epochs.size()) adt::fuzz::PropertyFailed("gnss_csv_fuzzer", "epoch count changed");
    const std::string twice = Rewrite(back, (adt::fuzz::ScratchDir() / "twice.csv").string());
    if (twice != once) adt::fuzz::PropertyFailed("gnss_csv_fuzzer", "write(read(write(read(x)))) != write(read(x))");
  });
  adt::fuzz::ExpectOnlyInputError("gnss_errors_csv_fuzzer", [&] { (void)adt::io::ReadGnssErrorCsv(path); });
  return 0;
}
