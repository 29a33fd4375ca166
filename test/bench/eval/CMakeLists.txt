# tests of bench/eval
