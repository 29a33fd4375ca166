# sim/truck: see the module's headers.
