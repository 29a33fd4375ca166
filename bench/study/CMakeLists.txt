# bench/study: robustness studies (adtbench study)
