duration: 3
