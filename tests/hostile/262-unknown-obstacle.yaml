obstacles:
  - {centre: [5, 5], radius: 1}
