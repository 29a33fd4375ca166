// The figures of one run, drawn from the in-memory adt::RunData (see core/run_data.h), so the
// bench draws them at the end of a run and `adtbench plot DIR` redraws them from the CSVs.
//
//   trajectory.png      top-down route, truth and every method's control-point track, truck
//                       outlines (both frames, wheels, hinge) at intervals; metres, equal aspect
//                       (paper Fig. 7 style)
//   errors_vs_time.png  heading, articulation and 3-D control-point error per method; shaded where
//                       inputs were float/none; marks where a wrong fix was active (paper Fig. 8)
//   static_test.png     control-point estimates around truth (E/N scatter) and heading and
//                       articulation over time (paper Fig. 6)
//   input_status.png    per antenna CLAS and reference RTK status, per pair moving-base status,
//                       over time, wrong fixes highlighted
//   scene_3d.png        GL perspective views of the truck on its terrain with the trajectory
//                       ribbon at chosen instants, labelled with cairo
//   error_cdf.png       empirical CDFs of |heading|, |articulation| and horizontal position error
//
// 2-D figures are also written as .svg when FigureOptions::write_svg. Estimates whose valid flag
// is false are never drawn as values. Method names appear exactly as in RunData::methods.
//
// Usage:
//   FigureOptions options;                                     // 1600 x 1000 px, text on
//   std::vector<std::string> files = RenderAllFigures(run, "results/run1/plots", options);
//   Image img = RenderErrorsFigure(run, options);              // one figure, in memory
//
// Every function throws adt::InputError if the run is inconsistent (see ValidateRunData) and
// RunError if a file cannot be written.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/fields.h"
#include "core/run_data.h"
#include "render/image.h"

namespace adt::render {

struct FigureOptions {
  int width_px = 1600;
  int height_px = 1000;
  double font_px = 17.0;
  bool draw_text = true;             // false: no glyphs (golden images independent of FreeType)
  bool write_svg = true;             // also write the 2-D figures as SVG
  double outline_interval_sec = 20.0;  // truck outlines on the trajectory figure
  int max_outlines = 40;
  // Instants of the 3-D views; empty: start, largest |articulation|, and the end of the run.
  std::vector<double> scene_times_sec;
  int scene_supersample = 2;         // GL renders at this multiple and is box-filtered down
  // Not scenario keys (the bench fills them from the truck and terrain options): the hinge height
  // above the ground (where the wheels sit in the section frames) and the terrain height
  // z(E, N). Without a terrain function the 3-D scene interpolates the ground under the hinge.
  double joint_height_m = 0.87;
  std::function<double(double e_m, double n_m)> terrain_height_m;

  template <class V>
  void VisitFields(V& v) {
    v("width_px", width_px, Field("px", "figure width").Range(200, 8000));
    v("height_px", height_px, Field("px", "figure height").Range(150, 8000));
    v("font_px", font_px, Field("px", "base font size").Range(4, 100));
    v("draw_text", draw_text, Field("", "draw text (off for golden-image tests)"));
    v("write_svg", write_svg, Field("", "also write 2-D figures as SVG"));
    v("outline_interval_sec", outline_interval_sec, Field("s", "truck outline spacing").Positive());
    v("max_outlines", max_outlines, Field("-", "at most this many truck outlines").Min(0));
    v("scene_times_sec", scene_times_sec, Field("s", "instants of the 3-D views (empty: automatic)"));
    v("scene_supersample", scene_supersample, Field("-", "GL supersampling factor").Range(1, 4));
  }
  bool IsValid(std::string* why) const;
};

// Throws InputError naming the inconsistency: empty truth, gnss/gnss_errors neither empty nor as
// long as truth, methods/estimates counts differing, an estimate series of the wrong length or
// with times that do not match truth, non-increasing truth times.
void ValidateRunData(const RunData& run);

// Heading (or articulation) series of the static figure, degrees: truth unwrapped along time and
// each estimate within +-180 deg of its truth (NaN where not valid), so the axis spans the
// variation, not the circle.
struct AngleSeriesDeg {
  std::vector<double> truth_deg;
  std::vector<std::vector<double>> estimates_deg;  // [method][epoch]
};
AngleSeriesDeg AngleSeriesForPlot(const RunData& run, bool heading);

// Every k-th epoch a run keeps for its figures so at most plot_max_epochs are drawn (0 = all):
// `run` decimates while it runs and `plot` the same way after reading the CSVs.
std::size_t PlotStride(std::size_t epochs, int plot_max_epochs);
// Keeps epochs 0, stride, 2 stride, ... of every series of `run`.
void DecimateRun(RunData* run, std::size_t stride);

// The ground the 3-D scene draws: heights z[j * nx + i] at (e0 + i step, n0 + j step).
struct SceneGround {
  double e0 = 0, n0 = 0, step = 1;
  int nx = 0, ny = 0;
  std::vector<double> z;
  double At(int i, int j) const { return z[static_cast<std::size_t>(j) * nx + i]; }
};
SceneGround BuildSceneGround(const RunData& run, const FigureOptions& options);
// Epochs of the 3-D views: the given scene_times_sec, else four distinct ones (start, both extreme
// articulations, middle; quarter points where these coincide).
std::vector<std::size_t> SceneViewEpochs(const RunData& run, const FigureOptions& options);

Image RenderTrajectoryFigure(const RunData& run, const FigureOptions& options);
Image RenderErrorsFigure(const RunData& run, const FigureOptions& options);
Image RenderStaticFigure(const RunData& run, const FigureOptions& options);
Image RenderStatusFigure(const RunData& run, const FigureOptions& options);
Image RenderSceneFigure(const RunData& run, const FigureOptions& options);
Image RenderCdfFigure(const RunData& run, const FigureOptions& options);

// File names (without directory) RenderAllFigures writes, PNG first then SVG.
std::vector<std::string> FigureFileNames(const FigureOptions& options);

// Renders every figure into `out_dir` (created if missing), each file written atomically.
// Returns the paths written.
std::vector<std::string> RenderAllFigures(const RunData& run, const std::string& out_dir,
                                          const FigureOptions& options);

}  // namespace adt::render
