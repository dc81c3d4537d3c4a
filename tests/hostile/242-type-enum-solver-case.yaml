controller:
  solver: Ipopt
