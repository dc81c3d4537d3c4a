forest:
  spacing: "1.5"
