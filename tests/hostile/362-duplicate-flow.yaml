goal: {tolerance: 0.1, tolerance: 0.2}
