controller:
  fault_injection:
    fraction: 1.5
