#include "bench/truck_shape.h"

#include "sim/truck/route.h"
#include "sim/truck/terrain.h"

namespace adt::bench {

TruckShape TruckShapeOf(const sim::TruckOptions& truck) {
  const sim::GeometryOptions& g = truck.geometry;
  TruckShape shape;
  shape.wheel_radius_m = g.wheel_radius_m;
  shape.track_m = g.track_m;
  shape.width_m = g.track_m + 0.3;
  shape.front_axle_x_m = {g.l_f_m};
  shape.rear_axle_x_m = {-(g.l_r_m - 0.5 * g.bogie_spacing_m), -(g.l_r_m + 0.5 * g.bogie_spacing_m)};
  // Outline: bumper ~1.2 wheel radii ahead of the front axle, tail ~1.3 radii behind the last axle.
  shape.front_length_m = g.l_f_m + 1.2 * g.wheel_radius_m;
  shape.rear_length_m = g.l_r_m + 0.5 * g.bogie_spacing_m + 1.3 * g.wheel_radius_m;
  return shape;
}

render::FigureOptions FigureOptionsOf(const Scenario& scenario) {
  render::FigureOptions f = scenario.output.figures;
  f.joint_height_m = scenario.truck.geometry.joint_height_m;
  f.terrain_height_m = [terrain = scenario.terrain](double e_m, double n_m) {
    return sim::TerrainHeight(terrain, e_m, n_m);
  };
  return f;
}

std::vector<Eigen::Vector2d> ReferencePathOf(const Scenario& scenario) {
  return sim::BuildReferencePath(scenario.route).points_W;
}

}  // namespace adt::bench
