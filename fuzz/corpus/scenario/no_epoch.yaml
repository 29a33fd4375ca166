name: x
duration_sec: 1e-3
route: {kind: straight}
