controller:
  discretization: rk4
