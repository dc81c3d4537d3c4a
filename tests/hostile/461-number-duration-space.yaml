duration: 3 0
