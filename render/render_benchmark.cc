// Times the figures of a synthetic 10-minute, 20 Hz, 3-method figure-8 run (12k epochs): all
// figures to PNG (and SVG) files including GL context creation, and each figure alone in memory.
// The target: all figures <= 2 s on one core.
//
// Usage: render_benchmark [--benchmark_filter=...]
//        ADT_RENDER_KEEP=/some/dir render_benchmark   keeps the files of the last iteration there.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/figures.h"
#include "render/synthetic_run.h"

namespace {

const adt::RunData& Run() {
  static const adt::RunData run = [] {
    adt::render::SyntheticRunOptions o;
    o.duration_sec = 600.0;
    o.rate_hz = 20.0;
    return adt::render::MakeSyntheticRun(o);
  }();
  return run;
}

std::string OutDir() {
  if (const char* keep = std::getenv("ADT_RENDER_KEEP")) return keep;
  return (std::filesystem::temp_directory_path() / ("adt_render_benchmark_" + std::to_string(::getpid()))).string();
}

void BM_AllFigures(benchmark::State& state) {
  adt::render::FigureOptions options;
  options.write_svg = state.range(0) != 0;
  const std::string dir = OutDir();
  for (auto _ : state) {
    auto files = adt::render::RenderAllFigures(Run(), dir, options);
    benchmark::DoNotOptimize(files);
  }
  state.counters["epochs"] = static_cast<double>(Run().truth.size());
  if (std::getenv("ADT_RENDER_KEEP") == nullptr) std::filesystem::remove_all(dir);
}
BENCHMARK(BM_AllFigures)->Arg(0)->Arg(1)->ArgName("svg")->Unit(benchmark::kMillisecond)->Iterations(3);

template <adt::render::Image (*F)(const adt::RunData&, const adt::render::FigureOptions&)>
void BM_Figure(benchmark::State& state) {
  const adt::render::FigureOptions options;
  for (auto _ : state) {
    adt::render::Image img = F(Run(), options);
    benchmark::DoNotOptimize(img.pixels.data());
  }
}
BENCHMARK(BM_Figure<adt::render::RenderTrajectoryFigure>)->Name("Trajectory")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Figure<adt::render::RenderErrorsFigure>)->Name("ErrorsVsTime")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Figure<adt::render::RenderStaticFigure>)->Name("StaticTest")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Figure<adt::render::RenderStatusFigure>)->Name("InputStatus")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Figure<adt::render::RenderSceneFigure>)->Name("Scene3d")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Figure<adt::render::RenderCdfFigure>)->Name("ErrorCdf")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
