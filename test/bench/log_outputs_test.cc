// What `estimate` writes without a reference: the availability table counted by hand, and the
// three truth-free figures drawn (non-blank) from estimates and statuses alone.
#include "bench/log_outputs.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "render/image.h"
#include "test/support/test_files.h"

namespace adt::bench {
namespace {

namespace fs = std::filesystem;

TEST(LogOutputs, AvailabilityCountsEachFlagOverAllEpochs) {
  AvailabilityCounter counter({"a", "b"});
  // Four epochs: a has heading on 3, articulation on 2, control point on 1, degraded on 1;
  // b has nothing valid.
  for (int k = 0; k < 4; ++k) {
    std::vector<StateEstimate> e(2);
    e[0].heading_valid = k < 3;
    e[0].articulation_valid = k < 2;
    e[0].control_point_valid = k == 0;
    e[0].degraded = k == 3;
    counter.Add(e);
  }
  EXPECT_EQ(counter.Markdown(),
            "| method | epochs | heading % | articulation % | control point % | degraded % |\n|---|---|---|---|---|---|\n"
            "| a | 4 | 75.0 | 50.0 | 25.0 | 25.0 |\n"
            "| b | 4 | 0.0 | 0.0 | 0.0 | 0.0 |\n");
}

// A log of a truck turning through +-180 deg with a status gap: each figure is written, and the
// status figure has pixels of the fix and float colours.
TEST(LogOutputs, FiguresNeedNoTruth) {
  const std::string dir = adt::test::FreshTempDir("log_outputs_figures");
  RunData run;
  run.name = "log";
  run.methods = {"m"};
  run.estimates.resize(1);
  for (int k = 0; k < 200; ++k) {
    GnssEpoch g;
    g.t_sec = 0.1 * k;
    for (auto& c : g.clas) c.status = k < 100 ? FixStatus::kFix : FixStatus::kFloat;
    g.moving_base[0].status = k % 50 < 40 ? FixStatus::kFix : FixStatus::kNone;
    run.gnss.push_back(g);
    StateEstimate e;
    e.t_sec = g.t_sec;
    e.heading_valid = e.articulation_valid = e.control_point_valid = k != 120;
    e.heading_rad = 3.0 + 0.01 * k;  // through +pi
    e.articulation_rad = 0.2 * std::sin(0.05 * k);
    e.p_WC_W = Eigen::Vector3d(10.0 * std::cos(0.01 * k), 10.0 * std::sin(0.01 * k), 0.0);
    run.estimates[0].push_back(e);
  }
  const std::vector<std::string> written = RenderLogFigures(run, dir + "/plots");
  ASSERT_EQ(written.size(), LogFigureFileNames().size());
  for (const std::string& p : written) {
    const render::Image img = render::ReadPng(p);
    std::size_t non_white = 0, fix_colour = 0, float_colour = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        const render::Rgba8 c = img.at(x, y);
        non_white += c.r < 250 || c.g < 250 || c.b < 250;
        fix_colour += c == render::Rgba8{0, 158, 115, 255};
        float_colour += c == render::Rgba8{230, 159, 0, 255};
      }
    }
    EXPECT_GT(non_white, 5000u) << p;
    if (p.ends_with("log_status.png")) {
      EXPECT_GT(fix_colour, 5000u);    // CLAS fix in the first half, MB 1-2 fix with gaps
      EXPECT_GT(float_colour, 5000u);  // CLAS float in the second half
    }
  }
  // Mismatched lengths are an error, not a crash.
  run.estimates[0].pop_back();
  EXPECT_THROW(RenderLogFigures(run, dir + "/plots"), InputError);
}

}  // namespace
}  // namespace adt::bench
