name: slow_settle
duration_sec: 1
truck: {physics: {step_sec: 0.0001, settle_sec: 30}}
output: {plots: false}
