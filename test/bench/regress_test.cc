#include "bench/regress.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

class RegressTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("adt_regress_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    Write("base.yaml", "name: b\nduration_sec: 30\nroute: {kind: circle}\noutput: {plots: false}\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string Read(const std::string& name) { return test::ReadFileText((dir_ / name).string()); }
  RegressArgs Args(const std::string& suite) {
    RegressArgs a;
    a.suite_file = (dir_ / suite).string();
    a.out_dir = (dir_ / "out").string();
    return a;
  }
  fs::path dir_;
};

TEST_F(RegressTest, BoundsPassAndFailWithJUnitCases) {
  Write("suite.yaml",
        "name: t\ngolden: golden.yaml\ncases:\n  - name: c\n    scenario: base.yaml\n    checks:\n"
        "      - {metric: epochs, min: 601}\n      - {metric: epochs, max: 600}\n"
        "    expect:\n      - {metric: epochs, min: 10000, what: \"a long run\"}\n");
  EXPECT_EQ(CommandRegress(Args("suite.yaml"), nullptr), 1);
  const std::string xml = Read("out/junit.xml");
  EXPECT_NE(xml.find("tests=\"3\" failures=\"2\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"epochs &gt;= 601\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"a long run (epochs &gt;= 10000)\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"actual 601, expected &lt;= 600\"/>"), std::string::npos) << xml;
}

TEST_F(RegressTest, GoldenBandsNeedAGoldenFileAndHoldAfterAnUpdate) {
  Write("suite.yaml",
        "name: t\ngolden: golden.yaml\ncases:\n  - name: c\n    scenario: base.yaml\n    checks:\n"
        "      - {metric: truth.clas_only.east_m.rms, golden: {rel_tol: 0.01}}\n");
  EXPECT_THROW(CommandRegress(Args("suite.yaml"), nullptr), InputError);
  RegressArgs update = Args("suite.yaml");
  update.update_golden = true;
  EXPECT_EQ(CommandRegress(update, nullptr), 0);
  ASSERT_TRUE(fs::exists(dir_ / "golden.yaml"));
  EXPECT_EQ(CommandRegress(Args("suite.yaml"), nullptr), 0);
  // A golden value 10 % off fails a 1 % band.
  std::string golden = Read("golden.yaml");
  const std::size_t at = golden.find("value: ") + 7;
  const double value = std::stod(golden.substr(at));
  golden.replace(at, golden.find(',', at) - at, std::to_string(value * 1.1));
  Write("golden.yaml", golden);
  EXPECT_EQ(CommandRegress(Args("suite.yaml"), nullptr), 1);
}

TEST_F(RegressTest, SuiteErrorsNameTheKey) {
  Write("bad.yaml", "name: t\ncases:\n  - name: c\n    scenario: base.yaml\n    checks:\n      - {metric: epochs, maxx: 1}\n");
  try {
    CommandRegress(Args("bad.yaml"), nullptr);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cases[0].checks[0].maxx: unknown key (did you mean 'max'?)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace adt::bench
