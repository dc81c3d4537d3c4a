vehicle:
  inertia: [[1], [2], [3]]
