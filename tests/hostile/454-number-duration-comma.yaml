duration: 1,5
