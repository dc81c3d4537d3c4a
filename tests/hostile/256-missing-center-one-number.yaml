obstacles:
  - {center: [5], radius: 0.5}
