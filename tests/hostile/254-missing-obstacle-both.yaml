obstacles:
  - {}
