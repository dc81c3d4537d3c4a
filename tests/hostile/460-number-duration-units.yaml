duration: 30s
