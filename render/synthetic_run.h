// A synthetic run with known answers, for tests, the benchmark and demos: the control point
// drives a figure-8 (lemniscate of Gerono) on gently rolling ground, or stands still, and each
// method's estimate is truth plus a documented, deterministic error, with scripted input outages
// and wrong fixes. No physics, no GNSS model: figures can be checked against closed forms.
//
// Usage:
//   SyntheticRunOptions o;  o.duration_sec = 600;  o.rate_hz = 20;
//   adt::RunData run = MakeSyntheticRun(o);   // methods clas_only, proposed, rtk_reference
#pragma once

#include <cstdint>
#include <string>

#include "core/fields.h"
#include "core/run_data.h"

namespace adt::render {

struct SyntheticRunOptions {
  double duration_sec = 600.0;
  double rate_hz = 20.0;
  bool is_static = false;          // truck parked at the origin, articulation static_articulation_deg
  double static_articulation_deg = 12.0;
  double figure8_half_width_m = 60.0;  // lemniscate x = A sin s, y = A sin s cos s
  double lap_sec = 100.0;
  std::uint64_t seed = 1;
  // Error scales (1-sigma) of the three methods: clas_only, proposed, rtk_reference.
  double clas_heading_sigma_deg = 0.9;
  double proposed_heading_sigma_deg = 0.025;
  double rtk_heading_sigma_deg = 0.02;
  double clas_position_sigma_m = 0.03;
  double proposed_position_sigma_m = 0.018;
  double rtk_position_sigma_m = 0.004;

  template <class V>
  void VisitFields(V& v) {
    v("duration_sec", duration_sec, Field("s", "length of the run").Positive());
    v("rate_hz", rate_hz, Field("Hz", "epoch rate").Positive());
    v("is_static", is_static, Field("", "parked truck (paper's static test)"));
    v("static_articulation_deg", static_articulation_deg, Field("deg", "hinge angle when parked"));
    v("figure8_half_width_m", figure8_half_width_m, Field("m", "lemniscate half width").Positive());
    v("lap_sec", lap_sec, Field("s", "time for one figure-8").Positive());
    v("seed", seed, Field("-", "seed of the error streams"));
    v("clas_heading_sigma_deg", clas_heading_sigma_deg, Field("deg", "").NonNegative());
    v("proposed_heading_sigma_deg", proposed_heading_sigma_deg, Field("deg", "").NonNegative());
    v("rtk_heading_sigma_deg", rtk_heading_sigma_deg, Field("deg", "").NonNegative());
    v("clas_position_sigma_m", clas_position_sigma_m, Field("m", "").NonNegative());
    v("proposed_position_sigma_m", proposed_position_sigma_m, Field("m", "").NonNegative());
    v("rtk_position_sigma_m", rtk_position_sigma_m, Field("m", "").NonNegative());
  }
};

// Scripted events (seconds, scaled to the run length d): CLAS antenna 3 float in [0.15d, 0.2d);
// all CLAS none in [0.5d, 0.52d) (clas_only and proposed invalid there); pair 1-2 float in
// [0.3d, 0.33d); wrong fix on CLAS antenna 2 in [0.7d, 0.73d) (clas_only jumps 0.15 m east and
// 2 deg in heading); wrong fix on pair 3-4 in [0.8d, 0.81d).
RunData MakeSyntheticRun(const SyntheticRunOptions& options);

// Joint height above the ground the synthetic run uses (the wheel radius).
double SyntheticGroundHeight(double e_m, double n_m);

}  // namespace adt::render
