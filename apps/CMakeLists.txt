# apps: see the module's headers.
