# env module: sources are added as the module grows.
