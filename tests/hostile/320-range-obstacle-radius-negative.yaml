obstacles:
  - {center: [5, 3], radius: -1}
