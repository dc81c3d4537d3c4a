duration: 1.e
