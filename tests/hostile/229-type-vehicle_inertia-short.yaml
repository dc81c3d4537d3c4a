vehicle:
  inertia: [1, 2]
