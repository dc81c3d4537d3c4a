vehicle: &b {mass: 1}
start:
  <<: *b
