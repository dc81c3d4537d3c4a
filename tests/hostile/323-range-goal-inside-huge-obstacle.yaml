obstacles:
  - {center: [0, 0], radius: 1e300}
