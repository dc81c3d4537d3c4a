seed: 1e30
