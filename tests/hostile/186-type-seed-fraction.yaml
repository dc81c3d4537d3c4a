seed: 1.5
