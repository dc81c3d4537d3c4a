controller:
  solver: osqp
