vehicle:
  inertia: 1
