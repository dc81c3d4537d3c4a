obstacles:
  - {center: [0.2, 0], radius: 0.5}
