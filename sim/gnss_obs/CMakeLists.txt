# sim/gnss_obs: observation-level GNSS (orbits, raw observations, RINEX, rnx2rtkp runs, the
# wrong-fix oracle). Links core and the solution-level error processes of sim/gnss; never the
# estimator. RTKLIB is a program it runs, not code it links.
adt_add_library(gnss_obs
  SOURCES orbits.cc obs_options.cc observations.cc rinex.cc rtklib_runner.cc oracle.cc moving_base_source.cc
  PUBLIC_DEPS adt::core adt::gnss adt::io)
