obstacles:
  - {center: [5, 1]}
