obstacles:
  - {radius: 0.5}
