obstacles: 3
