controller:
  stage2:
    terminal_level: 0
