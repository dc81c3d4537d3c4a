obstacles:
  - {center: [.inf, 0], radius: 0.5}
