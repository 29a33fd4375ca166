# sim/gnss: see the module's headers.
