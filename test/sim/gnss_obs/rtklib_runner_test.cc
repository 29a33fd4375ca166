#include "sim/gnss_obs/rtklib_runner.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/csv.h"
#include "core/error.h"
#include "test/support/test_files.h"

namespace adt::gnss_obs {
namespace {

bool HasLine(const std::string& text, const std::string& key, const std::string& value) {
  std::string padded = key;
  padded.resize(19, ' ');
  return text.find("\n" + padded + "=" + value + "\n") != std::string::npos;
}

TEST(RtklibOptions, EnumsAreNumbersAndSystemsABitmask) {
  ObservationOptions o;
  o.dual_frequency = false;
  o.galileo = true;
  o.gps = true;
  o.rtklib.elevation_mask_deg = 30.0;
  o.rtklib.ar_mode = ArMode::kFixAndHold;
  o.rtklib.ratio_threshold = 2.5;
  const std::string text = RtklibOptionsText(o, RtklibMode::kMovingBase);
  EXPECT_TRUE(HasLine(text, "pos1-posmode", "4"));
  EXPECT_TRUE(HasLine(text, "pos1-frequency", "1"));
  EXPECT_TRUE(HasLine(text, "pos1-navsys", "9"));
  EXPECT_TRUE(HasLine(text, "pos1-elmask", "30"));
  EXPECT_TRUE(HasLine(text, "pos1-ionoopt", "1"));
  EXPECT_TRUE(HasLine(text, "pos1-tropopt", "1"));
  EXPECT_TRUE(HasLine(text, "pos2-armode", "3"));
  EXPECT_TRUE(HasLine(text, "pos2-arthres", "2.5"));
  EXPECT_TRUE(HasLine(text, "out-solformat", "2"));
  o.galileo = false;
  o.dual_frequency = true;
  const std::string spp = RtklibOptionsText(o, RtklibMode::kSingle);
  EXPECT_TRUE(HasLine(spp, "pos1-posmode", "0"));
  EXPECT_TRUE(HasLine(spp, "pos1-navsys", "1"));
  EXPECT_TRUE(HasLine(spp, "pos1-frequency", "2"));
  EXPECT_TRUE(HasLine(spp, "out-solformat", "1"));
}

TEST(RtklibRunner, FindsProgramsOnPathAndNamesThePackageWhenMissing) {
  EXPECT_EQ(FindProgram("sh").find('/'), 0u);
  try {
    FindProgram("no-such-rnx2rtkp");
    FAIL();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("Debian package 'rtklib'"), std::string::npos);
  }
}

TEST(RtklibRunner, RunsJobsInParallelAndReportsTheFailingOne) {
  // A stand-in program: writes its -o file unless the rover is "bad.obs".
  const std::string dir = adt::test::FreshTempDir("runner_jobs");
  const std::string script = dir + "/fake.sh";
  WriteFileAtomic(script, "#!/bin/sh\nsleep 0.2\n[ \"$5\" = bad.obs ] && exit 3\necho solution > \"$4\"\n");
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  std::vector<RtklibJob> jobs;
  for (int i = 0; i < 4; ++i) {
    jobs.push_back({"p" + std::to_string(i) + ".pos", "r.obs", "b.obs", "p" + std::to_string(i) + ".log", "pair " + std::to_string(i)});
  }
  RunRnx2rtkp(script, dir, "x.conf", "nav.rnx", jobs, 4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(std::filesystem::exists(dir + "/p" + std::to_string(i) + ".pos"));
  jobs[2].rover_obs = "bad.obs";
  try {
    RunRnx2rtkp(script, dir, "x.conf", "nav.rnx", jobs, 2);
    FAIL();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("rnx2rtkp failed on pair 2 (exit 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adt::gnss_obs
