# tests of sim/truck: options validation, routes and kinematics, and the ODE simulation against
# the kinematic articulated model.
adt_add_test(sim_truck_options_test SOURCES truck_options_test.cc DEPS adt::truck)
adt_add_test(sim_truck_route_test SOURCES route_test.cc DEPS adt::truck)
adt_add_test(sim_truck_route_follower_test SOURCES route_follower_test.cc DEPS adt::truck)
adt_add_test(sim_truck_simulation_test SOURCES truck_simulation_test.cc DEPS adt::truck)
adt_add_test(sim_truck_terrain_test SOURCES terrain_test.cc DEPS adt::truck)
