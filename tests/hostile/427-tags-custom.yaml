vehicle: !quad {mass: 1}
