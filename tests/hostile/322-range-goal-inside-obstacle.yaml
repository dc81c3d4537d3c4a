goal:
  position: [5, 3, 1]
obstacles:
  - {center: [5, 3.2], radius: 0.5}
