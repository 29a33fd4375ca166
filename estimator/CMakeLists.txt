# estimator: see the module's headers.
