controller:
  stage2:
    terminal_level: 1000
