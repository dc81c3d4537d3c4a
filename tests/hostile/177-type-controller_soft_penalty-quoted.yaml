controller:
  soft_penalty: "1.5"
