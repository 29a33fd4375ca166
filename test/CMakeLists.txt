# One test executable per source file, mirroring the source tree.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(sim/truck)
add_subdirectory(sim/gnss)
add_subdirectory(estimator)
add_subdirectory(render)
add_subdirectory(bench)
add_subdirectory(bench/eval)
