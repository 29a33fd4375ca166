#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "render/figures.h"
#include "render/synthetic_run.h"

namespace adt::render {
namespace {

// A circle at constant articulation: the automatic view instants used to collapse onto one or two.
RunData CircleRun(double articulation_rad) {
  RunData run = MakeSyntheticRun([] {
    SyntheticRunOptions o;
    o.duration_sec = 40.0;
    o.rate_hz = 5.0;
    return o;
  }());
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const double a = 0.05 * static_cast<double>(k);
    TruthSample& t = run.truth[k];
    t.p_WC_W = Eigen::Vector3d(20.0 * std::cos(a), 20.0 * std::sin(a), 1.2);
    t.articulation_rad = articulation_rad;
  }
  return run;
}

TEST(SceneViewEpochs, FourDistinctViewsOnACircle) {
  const FigureOptions o;
  for (const double gamma : {0.3, 0.0}) {
    const RunData run = CircleRun(gamma);
    const std::vector<std::size_t> idx = SceneViewEpochs(run, o);
    EXPECT_EQ(idx.size(), 4u) << gamma;
    EXPECT_EQ(std::set<std::size_t>(idx.begin(), idx.end()).size(), idx.size()) << gamma;
    for (std::size_t k : idx) EXPECT_LT(k, run.truth.size());
  }
  // Given instants are kept as given.
  FigureOptions given;
  given.scene_times_sec = {1.0, 7.0};
  EXPECT_EQ(SceneViewEpochs(CircleRun(0.3), given), (std::vector<std::size_t>{5, 35}));
}

TEST(BuildSceneGround, DrawsTheTerrainModelNotTheHingeTrack) {
  // A 25% crossfall (rising to the north) under a track along the contour n = 0: the hinge track
  // is level, so interpolating it draws flat ground under a rolled truck.
  RunData run = CircleRun(0.0);
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    run.truth[k].p_WC_W = Eigen::Vector3d(0.5 * static_cast<double>(k), 0.0, 1.2);
  }
  FigureOptions o;
  o.joint_height_m = 1.2;
  const SceneGround track = BuildSceneGround(run, o);  // no terrain model: the old path
  o.terrain_height_m = [](double, double n_m) { return 0.25 * n_m; };
  const SceneGround model = BuildSceneGround(run, o);
  double track_span = 0.0, worst = 0.0;
  for (int j = 0; j < track.ny; ++j) {
    for (int i = 0; i < track.nx; ++i) track_span = std::max(track_span, std::abs(track.At(i, j)));
  }
  for (int j = 0; j < model.ny; ++j) {
    for (int i = 0; i < model.nx; ++i) {
      worst = std::max(worst, std::abs(model.At(i, j) - 0.25 * (model.n0 + j * model.step)));
    }
  }
  EXPECT_LT(track_span, 1e-9);  // what the figure drew before: flat
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(model.At(0, model.ny - 1) - model.At(0, 0), 0.25 * 2 * 40.0 * 0.99);  // the margin's rise
  // 200 cells over the 180 m extent: 0.9 m, about 17 per wavelength of a 15 m heightfield.
  EXPECT_LE(model.step, 180.0 / 200.0 + 1e-12);
}

TEST(RenderSceneFigure, ThreeViewsFillOneRow) {
  FigureOptions o;
  o.width_px = 600;
  o.height_px = 300;
  o.draw_text = false;
  o.scene_supersample = 1;
  o.scene_times_sec = {1.0, 10.0, 20.0};
  const Image img = RenderSceneFigure(CircleRun(0.3), o);
  // The bottom-right quarter is a view (not the background) when the three views share one row.
  const Rgba8 bg = img.at(img.width - 2, img.height - 2);
  int differ = 0;
  for (int y = img.height / 2; y < img.height - 40; y += 7) {
    for (int x = img.width / 2; x < img.width - 10; x += 7) {
      const Rgba8& p = img.at(x, y);
      differ += (p.r != bg.r || p.g != bg.g || p.b != bg.b) ? 1 : 0;
    }
  }
  EXPECT_GT(differ, 50);
}

}  // namespace
}  // namespace adt::render
