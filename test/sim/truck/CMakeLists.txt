# tests of sim/truck
