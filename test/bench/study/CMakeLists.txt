# tests of bench/study
