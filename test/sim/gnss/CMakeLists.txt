# tests of sim/gnss
