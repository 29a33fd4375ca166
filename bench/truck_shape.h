// What the bench derives from the truck options for drawing and for redrawing without rerunning.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "bench/scenario.h"
#include "core/run_data.h"

namespace adt::bench {

// Plan-view drawing dimensions of the truck described by the options.
TruckShape TruckShapeOf(const sim::TruckOptions& truck);
// The figure options of a scenario, with what the truck options determine filled in.
render::FigureOptions FigureOptionsOf(const Scenario& scenario);
// The route's reference path (E, N) in W, as the run's figures draw it.
std::vector<Eigen::Vector2d> ReferencePathOf(const Scenario& scenario);

}  // namespace adt::bench
