forest:
  enabled: false
  enabled: true
