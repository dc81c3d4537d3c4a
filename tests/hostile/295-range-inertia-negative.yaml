vehicle:
  inertia: [1e-3, -1e-3, 1e-3]
