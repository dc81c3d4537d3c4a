obstacles:
  - 3
