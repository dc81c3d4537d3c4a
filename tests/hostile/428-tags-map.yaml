vehicle: !!map {mass: 1}
