#include "render/figures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>
#include <filesystem>

#include "core/angles.h"
#include "core/error.h"
#include "render/gl_context.h"
#include "render/synthetic_run.h"

namespace adt::render {
namespace {

RunData SmallRun() {
  SyntheticRunOptions o;
  o.duration_sec = 60.0;
  o.rate_hz = 5.0;
  o.lap_sec = 30.0;
  return MakeSyntheticRun(o);
}

FigureOptions SmallOptions() {
  FigureOptions o;
  o.width_px = 480;
  o.height_px = 300;
  o.font_px = 10.0;
  o.write_svg = false;
  return o;
}

using RenderFn = Image (*)(const RunData&, const FigureOptions&);
const std::vector<std::pair<const char*, RenderFn>>& AllFigures() {
  static const std::vector<std::pair<const char*, RenderFn>> figures = [] {
    std::vector<std::pair<const char*, RenderFn>> f = {
        {"trajectory", &RenderTrajectoryFigure}, {"errors", &RenderErrorsFigure}, {"static", &RenderStaticFigure},
        {"status", &RenderStatusFigure},         {"cdf", &RenderCdfFigure}};
    if (GlContext::Available()) f.emplace_back("scene", &RenderSceneFigure);  // not in ADT_GL=off builds
    return f;
  }();
  return figures;
}

TEST(ValidateRunData, RejectsInconsistentInputInEveryFigure) {
  const RunData good = SmallRun();
  EXPECT_NO_THROW(ValidateRunData(good));
  std::vector<std::pair<std::string, RunData>> bad;
  RunData r = good;
  r.estimates[1].pop_back();
  bad.emplace_back("estimates shorter than truth", r);
  r = good;
  r.methods.pop_back();
  bad.emplace_back("methods/estimates count", r);
  r = good;
  r.gnss.pop_back();
  bad.emplace_back("gnss length", r);
  r = good;
  r.gnss_errors.resize(3);
  bad.emplace_back("gnss_errors length", r);
  r = good;
  r.estimates[0][10].t_sec += 0.1;
  bad.emplace_back("estimate time mismatch", r);
  r = good;
  r.truth[5].t_sec = r.truth[4].t_sec;
  for (auto& series : r.estimates) series[5].t_sec = r.truth[5].t_sec;
  bad.emplace_back("non-increasing truth time", r);
  r = good;
  r.truth.clear();
  bad.emplace_back("empty truth", r);
  for (const auto& [what, run] : bad) {
    EXPECT_THROW(ValidateRunData(run), InputError) << what;
    for (const auto& [name, fn] : AllFigures()) EXPECT_THROW(fn(run, SmallOptions()), InputError) << what << " " << name;
  }
}

TEST(ValidateRunData, MessageNamesTheMethod) {
  RunData r = SmallRun();
  r.estimates[2].resize(7);
  try {
    ValidateRunData(r);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rtk_reference"), std::string::npos) << e.what();
  }
}

TEST(FigureOptions, InvalidOptionsAreRejected) {
  FigureOptions o = SmallOptions();
  o.scene_supersample = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("scene_supersample"), std::string::npos);
  EXPECT_THROW(RenderErrorsFigure(SmallRun(), o), InputError);
}

// Values behind false valid flags must not reach the page: changing them changes no pixel.
TEST(Figures, InvalidEstimatesAreNotDrawn) {
  const RunData a = SmallRun();
  RunData b = a;
  int invalid = 0;
  for (auto& series : b.estimates) {
    for (auto& e : series) {
      if (!e.heading_valid) e.heading_rad = -1.0, ++invalid;
      if (!e.articulation_valid) e.articulation_rad = 2.0;
      if (!e.control_point_valid) e.p_WC_W = Eigen::Vector3d(-50.0, 77.0, 3.0);
    }
  }
  ASSERT_GT(invalid, 0);  // the synthetic run has a CLAS outage
  for (const auto& [name, fn] : AllFigures()) {
    const ImageDiff d = CompareImages(fn(a, SmallOptions()), fn(b, SmallOptions()), 0);
    EXPECT_EQ(d.max_channel_difference, 0) << name;
  }
  // ...while changing a valid value does change the errors figure.
  b.estimates[0][1].heading_rad += 0.5;
  EXPECT_GT(CompareImages(RenderErrorsFigure(a, SmallOptions()), RenderErrorsFigure(b, SmallOptions()), 0)
                .max_channel_difference,
            0);
}

TEST(Figures, DeterministicBitForBit) {
  const RunData run = SmallRun();
  for (const auto& [name, fn] : AllFigures()) {
    const ImageDiff d = CompareImages(fn(run, SmallOptions()), fn(run, SmallOptions()), 0);
    EXPECT_TRUE(d.same_size) << name;
    EXPECT_EQ(d.max_channel_difference, 0) << name;
  }
}

// Golden image of a deterministic synthetic figure with text off (FreeType glyphs vary by
// version). Regenerate deliberately with ADT_UPDATE_GOLDEN=1 and look at it before committing.
TEST(Figures, ErrorsFigureMatchesGolden) {
  FigureOptions o = SmallOptions();
  o.draw_text = false;
  const Image img = RenderErrorsFigure(SmallRun(), o);
  const std::string golden = std::string(ADT_SOURCE_DIR) + "/test/render/golden/errors_vs_time_small.png";
  if (std::getenv("ADT_UPDATE_GOLDEN") != nullptr) WritePngAtomic(img, golden);
  const Image expected = ReadPng(golden);
  const ImageDiff d = CompareImages(img, expected, 24);
  ASSERT_TRUE(d.same_size);
  // Anti-aliasing may differ between cairo/pixman builds on edge pixels only.
  EXPECT_LT(d.fraction_differing, 0.005) << "max channel difference " << d.max_channel_difference;
}

TEST(RenderAllFigures, WritesStableNamesAtomically) {
  const auto dir = std::filesystem::temp_directory_path() / ("adt_render_all_" + std::to_string(::getpid()));
  FigureOptions o = SmallOptions();
  o.write_svg = true;
  const std::vector<std::string> written = RenderAllFigures(SmallRun(), (dir / "plots").string(), o);
  const std::vector<std::string> names = FigureFileNames(o);
  ASSERT_EQ(written.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(std::filesystem::path(written[i]).filename().string(), names[i]);
    EXPECT_TRUE(std::filesystem::exists(written[i])) << written[i];
    if (names[i].ends_with(".png")) {
      const Image img = ReadPng(written[i]);
      EXPECT_EQ(img.width, o.width_px);
      EXPECT_EQ(img.height, o.height_px);
    }
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir / "plots")) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
  std::filesystem::remove_all(dir);
}

TEST(AngleSeriesForPlot, HeadingNearTheWrapStaysNearTruth) {
  // Parked at heading 180 deg: truth and estimates flip between +180 and -180 deg. The plotted
  // series must span the noise (about +-0.5 deg), not the circle.
  SyntheticRunOptions o;
  o.duration_sec = 60.0;
  o.rate_hz = 5.0;
  o.is_static = true;
  RunData run = MakeSyntheticRun(o);
  const double kPi = 3.14159265358979323846;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const double wobble = (k % 2 == 0 ? 1.0 : -1.0) * 1e-3;  // crosses +-180 deg every epoch
    run.truth[k].heading_rad = WrapToPi(kPi + wobble);
    for (auto& series : run.estimates) {
      series[k].heading_rad = WrapToPi(kPi - wobble + 0.004 * std::sin(0.3 * static_cast<double>(k)));
    }
  }
  const AngleSeriesDeg a = AngleSeriesForPlot(run, true);
  double lo = 1e9, hi = -1e9;
  auto span = [&](const std::vector<double>& v) {
    for (double x : v) {
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    }
  };
  span(a.truth_deg);
  for (const auto& v : a.estimates_deg) span(v);
  EXPECT_LT(hi - lo, 1.0) << lo << " .. " << hi;
  EXPECT_NEAR(std::abs(a.truth_deg.front()), 180.0, 0.1);
  // Invalid estimates stay NaN.
  run.estimates[0][3].heading_valid = false;
  EXPECT_TRUE(std::isnan(AngleSeriesForPlot(run, true).estimates_deg[0][3]));
}

TEST(PlotStride, KeepsAtMostTheMaximumAndEveryEpochWhenUnlimited) {
  EXPECT_EQ(PlotStride(12001, 0), 1u);
  EXPECT_EQ(PlotStride(100, 200), 1u);
  EXPECT_EQ(PlotStride(12001, 5000), 3u);  // 4001 kept
  EXPECT_LE((12001 + PlotStride(12001, 5000) - 1) / PlotStride(12001, 5000), 5000u);
  RunData run = SmallRun();  // 301 epochs
  const std::size_t n = run.truth.size();
  DecimateRun(&run, 4);
  const std::size_t kept = (n + 3) / 4;
  EXPECT_EQ(run.truth.size(), kept);
  EXPECT_EQ(run.gnss.size(), kept);
  EXPECT_EQ(run.gnss_errors.size(), kept);
  for (const auto& e : run.estimates) EXPECT_EQ(e.size(), kept);
  EXPECT_DOUBLE_EQ(run.truth[1].t_sec, 4 * 0.2);
  EXPECT_NO_THROW(ValidateRunData(run));
}

struct FigureKeys {
  std::vector<std::string> names;
  template <class T>
  void operator()(std::string_view key, T&, const FieldInfo&) {
    names.emplace_back(key);
  }
};

TEST(FigureOptions, EveryKeyIsHonouredNoneSilentlyOverwritten) {
  // The hinge height is the truck's (the bench sets it from truck.geometry); a figure key of that
  // name was accepted and then overwritten, so it must not be a key at all.
  FigureKeys keys;
  FigureOptions o;
  o.VisitFields(keys);
  EXPECT_EQ(std::find(keys.names.begin(), keys.names.end(), "joint_height_m"), keys.names.end());
  EXPECT_NE(std::find(keys.names.begin(), keys.names.end(), "scene_times_sec"), keys.names.end());
}

}  // namespace
}  // namespace adt::render
