# bench: see the module's headers.
