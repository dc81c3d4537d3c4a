base: &b {mass: 1}
vehicle:
  <<: *b
