# tests of estimator
