vehicle:
  inertia: [a, b, c]
