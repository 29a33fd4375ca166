name: tiny
duration_sec: 1
gnss: {rate_hz: 5}
estimator: {methods: [{name: proposed}]}
output: {plots: false, table: static}
