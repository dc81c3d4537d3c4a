duration: 1:30
