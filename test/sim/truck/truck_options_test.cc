#include "sim/truck/truck_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "sim/truck/truck_simulation.h"

namespace adt::sim {
namespace {

TEST(TruckOptionsTest, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(TruckOptions{}.IsValid(&why)) << why;
  EXPECT_TRUE(TerrainOptions{}.IsValid(&why)) << why;
  EXPECT_TRUE(RouteOptions{}.IsValid(&why)) << why;
}

TEST(TruckOptionsTest, ArticulationLimitMustBeBelowNinetyDegrees) {
  TruckOptions truck;
  truck.articulation.limit_deg = 90.0;
  std::string why;
  EXPECT_FALSE(truck.IsValid(&why));
  EXPECT_NE(why.find("articulation.limit_deg"), std::string::npos) << why;
  truck.articulation.limit_deg = 0.0;
  EXPECT_FALSE(truck.IsValid(&why));
  truck.articulation.limit_deg = 89.0;
  EXPECT_TRUE(truck.IsValid(&why)) << why;
}

TEST(TruckOptionsTest, RejectsNonFiniteAndOutOfRangeValuesNamingTheKey) {
  struct Case {
    void (*mutate)(TruckOptions*);
    const char* key;
  };
  const Case cases[] = {
      {[](TruckOptions* t) { t->physics.step_sec = -0.001; }, "physics.step_sec"},
      {[](TruckOptions* t) { t->physics.step_sec = std::numeric_limits<double>::quiet_NaN(); }, "physics.step_sec"},
      {[](TruckOptions* t) { t->geometry.l_f_m = 0.0; }, "geometry.l_f_m"},
      {[](TruckOptions* t) { t->mass.front_mass_kg = -1.0; }, "mass.front_mass_kg"},
      {[](TruckOptions* t) { t->mass.front_box_m[1] = std::numeric_limits<double>::infinity(); }, "mass.front_box_m[1]"},
      {[](TruckOptions* t) { t->tyre.friction_coefficient = 0.0; }, "tyre.friction_coefficient"},
      {[](TruckOptions* t) { t->articulation.max_rate_deg_per_sec = 0.0; }, "articulation.max_rate_deg_per_sec"},
      {[](TruckOptions* t) { t->physics.quick_step_iterations = 0; }, "physics.quick_step_iterations"},
      {[](TruckOptions* t) { t->geometry.bogie_spacing_m = 7.0; }, "geometry.bogie_spacing_m"},
  };
  for (const Case& c : cases) {
    TruckOptions truck;
    c.mutate(&truck);
    std::string why;
    EXPECT_FALSE(truck.IsValid(&why)) << c.key;
    EXPECT_NE(why.find(c.key), std::string::npos) << "expected " << c.key << " in: " << why;
  }
}

TEST(TruckOptionsTest, RouteAndTerrainChecks) {
  std::string why;
  RouteOptions route;
  route.kind = RouteKind::kWaypoints;
  route.waypoints = {{0.0, 0.0}};
  EXPECT_FALSE(route.IsValid(&why));
  EXPECT_NE(why.find("waypoints"), std::string::npos) << why;
  route.waypoints = {{0.0, 0.0}, {0.0, 0.05}};
  EXPECT_FALSE(route.IsValid(&why));
  route.waypoints = {{0.0, 0.0}, {30.0, 0.0}};
  EXPECT_TRUE(route.IsValid(&why)) << why;
  route.speed_mps = -1.0;
  EXPECT_FALSE(route.IsValid(&why));
  EXPECT_NE(why.find("speed_mps"), std::string::npos) << why;

  TerrainOptions terrain;
  terrain.kind = TerrainKind::kHeightfield;
  terrain.heightfield_amplitude_m = 2.0;
  terrain.heightfield_wavelength_m = 10.0;  // grade 2*pi*2/10 = 1.26
  EXPECT_FALSE(terrain.IsValid(&why));
  EXPECT_NE(why.find("heightfield_amplitude_m"), std::string::npos) << why;
}

TEST(TruckOptionsTest, RoughnessGridChecksNameTheKey) {
  struct Case {
    void (*mutate)(TerrainOptions*);
    const char* key;
  };
  const Case cases[] = {
      {[](TerrainOptions* t) { t->iso8608_grid_points = 1000; }, "iso8608_grid_points"},
      {[](TerrainOptions* t) { t->iso8608_grid_points = 4096; }, "iso8608_grid_points"},
      {[](TerrainOptions* t) { t->iso8608_max_cycles_per_m = 2.0; }, "iso8608_max_cycles_per_m"},  // 0.2 m grid
      {[](TerrainOptions* t) { t->iso8608_min_cycles_per_m = 1.0; }, "iso8608_min_cycles_per_m"},
      {[](TerrainOptions* t) { t->iso8608_min_cycles_per_m = 0.005; }, "iso8608_min_cycles_per_m"},  // 204.8 m
      {[](TerrainOptions* t) { t->crossfall_pct = 50.0; }, "crossfall_pct"},
  };
  for (const Case& c : cases) {
    TerrainOptions terrain;
    terrain.iso8608_class = RoughnessClass::kD;
    std::string why;
    ASSERT_TRUE(terrain.IsValid(&why)) << why;
    c.mutate(&terrain);
    EXPECT_FALSE(terrain.IsValid(&why)) << c.key;
    EXPECT_NE(why.find(c.key), std::string::npos) << "expected " << c.key << " in: " << why;
  }
  RoughnessClass rc = RoughnessClass::kNone;
  EXPECT_TRUE(EnumFromString("E", &rc));
  EXPECT_EQ(rc, RoughnessClass::kE);
  EXPECT_EQ(EnumToString(RoughnessClass::kNone), "none");
}

TEST(TruckOptionsTest, CabMountChecksNameTheKey) {
  struct Case {
    void (*mutate)(TruckOptions*);
    const char* key;
  };
  const Case cases[] = {
      {[](TruckOptions* t) { t->cab.mass_kg = 8000.0; }, "cab.mass_kg"},  // half of the 15 t front
      // sqrt(1e8 / 2500) * 0.005 = 1.0: the explicit mount would be inaccurate or unstable.
      {[](TruckOptions* t) { t->cab.stiffness_n_per_m[2] = 1e8; }, "cab.stiffness_n_per_m[2]"},
      {[](TruckOptions* t) { t->cab.damping_n_s_per_m[1] = 5e5; }, "cab.damping_n_s_per_m[1]"},
      {[](TruckOptions* t) { t->cab.rotational_stiffness_nm_per_rad[0] = 3e4; }, "cab.rotational_stiffness_nm_per_rad[0]"},
      {[](TruckOptions* t) { t->cab.com_height_m = -1.0; }, "cab.com_height_m"},
      // 5 m above the mounts the horizontal springs' lever (k h^2 = 4e7 N m/rad on ~1.8e3 kg m^2)
      // outruns the 5 ms step (it aborted ODE before this check).
      {[](TruckOptions* t) { t->cab.com_height_m = 5.0; }, "cab.rotational_stiffness_nm_per_rad[0]"},
      {[](TruckOptions* t) { t->cab.p_JM_F_m[0] = -30.0; }, "cab.p_JM_F_m"},
  };
  for (const Case& c : cases) {
    TruckOptions truck;
    truck.cab.enabled = true;
    std::string why;
    ASSERT_TRUE(truck.IsValid(&why)) << why;
    c.mutate(&truck);
    EXPECT_FALSE(truck.IsValid(&why)) << c.key;
    EXPECT_NE(why.find(c.key), std::string::npos) << "expected " << c.key << " in: " << why;
  }
  TruckOptions off;
  off.cab.stiffness_n_per_m[2] = 1e8;  // not checked while the cab is off
  std::string why;
  EXPECT_TRUE(off.IsValid(&why)) << why;
}

TEST(TruckOptionsTest, EnumNamesRoundTrip) {
  Stepper stepper = Stepper::kWorldStep;
  EXPECT_TRUE(EnumFromString("quick_step", &stepper));
  EXPECT_EQ(stepper, Stepper::kQuickStep);
  EXPECT_EQ(EnumToString(RouteKind::kFigure8), "figure8");
  EXPECT_EQ(EnumToString(TerrainKind::kHeightfield), "heightfield");
  RouteKind kind;
  EXPECT_FALSE(EnumFromString("figure_8", &kind));
}

TEST(TruckSimulationOptionsTest, ConstructorThrowsInputErrorNamingTheKey) {
  TruckOptions truck;
  truck.physics.step_sec = 0.0;
  try {
    TruckSimulation sim(truck, TerrainOptions{}, RouteOptions{});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truck.physics.step_sec"), std::string::npos) << e.what();
  }
}

TEST(TruckSimulationOptionsTest, LobeTighterThanTheArticulationAllowsIsRejected) {
  // A 6 m lobe needs ~58 deg articulation at the default geometry (limit 45).
  RouteOptions route;
  route.figure8_lobe_radius_m = 6.0;
  try {
    TruckSimulation sim(TruckOptions{}, TerrainOptions{}, route);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("route.figure8_lobe_radius_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adt::sim
