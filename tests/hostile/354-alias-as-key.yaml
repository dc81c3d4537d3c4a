name: &k mass
vehicle:
  *k : 1
