name: huge_lobe
duration_sec: 2
route: {kind: figure8, figure8_lobe_radius_m: 2e7}
output: {plots: false}
