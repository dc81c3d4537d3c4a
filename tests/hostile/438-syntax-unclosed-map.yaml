vehicle: {mass: 1
