# render: see the module's headers.
