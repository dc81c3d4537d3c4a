duration: 1_000
