name: draws
base: base.yaml
parameters:
  - {key: gnss.clas.white_sigma_h_m, draw: {distribution: uniform, min: 0.001, max: 0.01, count: 3, seed: 3}}
  - {key: gnss.noise_scale, draw: {distribution: log_uniform, min: 0.1, max: 10, count: 2}}
  - {key: route.start_x_m, draw: {distribution: normal, mean: 0, std: 5, count: 2}}
