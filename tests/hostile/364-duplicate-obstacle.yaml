obstacles:
  - {center: [5, 5], radius: 1, radius: 2}
