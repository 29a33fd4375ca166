// `adtbench reproduce paper`: the cell aggregation against closed forms, the roles of the cells,
// and the command end to end on 2 seeds of 3-second tests (resumed on a second call).
#include "bench/reproduce.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>

#include "bench/pipeline.h"
#include "bench/sweep.h"
#include "core/csv.h"
#include "core/error.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;
using eval::PaperRow;
using eval::PaperTable;

TEST(ReproduceTest, CellSummaryMatchesClosedForms) {
  // {1, 2, 3, 4}: mean 2.5, sample std sqrt(5/3), 95 % half-width t(0.975, 3) std / 2 with
  // t(0.975, 3) = 3.182446; type-7 percentiles 1 + 0.025 * 3 and 4 - 0.025 * 3.
  const std::vector<double> v = {4.0, std::nan(""), 1.0, 3.0, 2.0};
  const CellSummary s = SummariseCell(v, 2.0);
  const double half = 3.182446305 * std::sqrt(5.0 / 3.0) / 2.0;
  EXPECT_EQ(s.mean.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean.mean, 2.5);
  EXPECT_NEAR(s.mean.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(s.mean.lo, 2.5 - half, 1e-8);
  EXPECT_NEAR(s.mean.hi, 2.5 + half, 1e-8);
  EXPECT_NEAR(s.spread_lo, 1.075, 1e-12);
  EXPECT_NEAR(s.spread_hi, 3.925, 1e-12);
  EXPECT_DOUBLE_EQ(s.ratio, 1.25);
  EXPECT_NEAR(s.ratio_lo, (2.5 - half) / 2.0, 1e-8);
  EXPECT_NEAR(s.ratio_hi, (2.5 + half) / 2.0, 1e-8);

  const CellSummary none = SummariseCell(v, std::nullopt);
  EXPECT_TRUE(std::isnan(none.ratio));
  const std::vector<double> one = {3.0};
  const CellSummary single = SummariseCell(one, 1.5);
  EXPECT_DOUBLE_EQ(single.ratio, 2.0);
  EXPECT_TRUE(std::isnan(single.ratio_lo));  // no interval from one seed
}

TEST(ReproduceTest, RolesFollowTheCalibrationRule) {
  for (PaperTable t : {PaperTable::kStatic, PaperTable::kKinematic}) {
    for (int r = 0; r < eval::kNumPaperRows; ++r) {
      EXPECT_EQ(RoleOf(t, "clas_only", static_cast<PaperRow>(r)), CellRole::kCalibrated);
      EXPECT_EQ(RoleOf(t, "proposed", static_cast<PaperRow>(r)), CellRole::kPrediction);
    }
  }
  EXPECT_EQ(RoleOf(PaperTable::kStatic, "rtk_reference", PaperRow::kEastCm), CellRole::kCalibrated);
  EXPECT_EQ(RoleOf(PaperTable::kStatic, "rtk_reference", PaperRow::kUpCm), CellRole::kCalibrated);
  // RTK-GNSS angles come from the moving base, which is not tuned to the paper.
  EXPECT_EQ(RoleOf(PaperTable::kStatic, "rtk_reference", PaperRow::kOrientationDeg), CellRole::kPrediction);
  EXPECT_EQ(RoleOf(PaperTable::kKinematic, "rtk_reference", PaperRow::kEastCm), CellRole::kNoPaperValue);
}

ReproduceArgs ShortArgs(const std::string& out) {
  ReproduceArgs a;
  a.seeds = 2;
  a.out_dir = out;
  a.scenario_dir = std::string(ADT_SOURCE_DIR) + "/scenarios";
  a.overrides = {"duration_sec=3"};
  a.jobs = 2;
  a.quiet = true;
  return a;
}

TEST(ReproduceTest, EndToEndOnTwoShortSeedsAndResumes) {
  const std::string out = adt::test::FreshTempDir("reproduce_e2e");
  const std::atomic<bool> cancel{false};
  ASSERT_EQ(CommandReproduce(ShortArgs(out), &cancel), 0);
  for (const char* f : {"paper_tables.md", "paper_tables.json", "paper_distributions.png"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  }
  const nlohmann::json j = nlohmann::json::parse(adt::test::ReadFileText(out + "/paper_tables.json"));
  // Per test: 3 methods x 5 rows against truth, 2 methods x 5 rows against rtk_reference.
  ASSERT_EQ(j["cells"].size(), 2u * (15u + 10u));
  int checked = 0;
  for (const auto& c : j["cells"]) {
    EXPECT_EQ(c["n"].get<int>(), 2) << c.dump();
    ASSERT_EQ(c["per_seed"].size(), 2u);
    // The mean is the mean of the per-seed values, which are the runs' own metrics.
    const double a = c["per_seed"][0].get<double>(), b = c["per_seed"][1].get<double>();
    EXPECT_NEAR(c["mean"].get<double>(), 0.5 * (a + b), 1e-12);
    if (c["test"] == "static" && c["procedure"] == "truth" && c["method"] == "clas_only" &&
        c["quantity"] == "heading_deg") {
      const CsvTable t = CsvTable::Read(out + "/static/runs/" + RunDirName(1) + "/" + kFlatMetricsFile);
      for (std::size_t r = 0; r < t.rows(); ++r) {
        if (t.Text(r, t.Column("key")) == "truth.clas_only.heading_deg.std") {
          EXPECT_EQ(b, t.Number(r, t.Column("value")));
          ++checked;
        }
      }
      EXPECT_EQ(c["role"], "calibrated");
      EXPECT_DOUBLE_EQ(c["paper"].get<double>(), 0.112);
    }
  }
  EXPECT_EQ(checked, 1);
  const std::string md = adt::test::ReadFileText(out + "/paper_tables.md");
  EXPECT_NE(md.find("Table 1 (static test)"), std::string::npos);
  EXPECT_NE(md.find("against rtk_reference"), std::string::npos);
  EXPECT_NE(md.find("4 runs executed, 0 already finished"), std::string::npos);

  // A second call finds every run finished and writes the same cells.
  ASSERT_EQ(CommandReproduce(ShortArgs(out), &cancel), 0);
  const nlohmann::json again = nlohmann::json::parse(adt::test::ReadFileText(out + "/paper_tables.json"));
  EXPECT_EQ(again["cells"], j["cells"]);
  EXPECT_NE(adt::test::ReadFileText(out + "/paper_tables.md").find("0 runs executed, 4 already finished"),
            std::string::npos);
}

TEST(ReproduceTest, ShardRunsItsPartAndDefersTheReport) {
  const std::string out = adt::test::FreshTempDir("reproduce_shard");
  const std::atomic<bool> cancel{false};
  ReproduceArgs a = ShortArgs(out);
  a.shard = "0/2";
  ASSERT_EQ(CommandReproduce(a, &cancel), 0);
  EXPECT_FALSE(fs::exists(fs::path(out) / "paper_tables.json"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "static/runs" / RunDirName(0) / kRunMarkerFile));
  EXPECT_FALSE(fs::exists(fs::path(out) / "static/runs" / RunDirName(1) / kRunMarkerFile));
}

TEST(ReproduceTest, BadInputIsAnInputError) {
  const std::string out = adt::test::FreshTempDir("reproduce_bad");
  const std::atomic<bool> cancel{false};
  ReproduceArgs a = ShortArgs(out);
  a.seeds = 1;
  EXPECT_THROW(CommandReproduce(a, &cancel), InputError);
  a = ShortArgs(out);
  a.scenario_dir = out + "/nowhere";
  EXPECT_THROW(CommandReproduce(a, &cancel), InputError);
  a = ShortArgs(out);
  a.overrides = {"no_equals_sign"};
  EXPECT_THROW(CommandReproduce(a, &cancel), InputError);
  a = ShortArgs(out);
  a.what = "thesis";
  EXPECT_THROW(CommandReproduce(a, &cancel), InputError);
}

}  // namespace
}  // namespace adt::bench
