name: [a, b]
