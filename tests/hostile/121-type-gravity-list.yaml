gravity: [1, 2]
