seed: 1e3
