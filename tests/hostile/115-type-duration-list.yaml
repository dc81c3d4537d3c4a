duration: [1, 2]
