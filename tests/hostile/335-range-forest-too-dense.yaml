forest:
  enabled: true
  count: [40, 40]
  radius: [1, 1]
  length: 4
