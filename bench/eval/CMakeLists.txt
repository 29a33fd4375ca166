# bench/eval: metrics, report writers and run files
