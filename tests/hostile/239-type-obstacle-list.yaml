obstacles:
  - [1, 2, 0.5]
