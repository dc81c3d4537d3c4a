obstacles:
  - center: [5, 1]
  - center: [6, 2]
    radius: 0.3
