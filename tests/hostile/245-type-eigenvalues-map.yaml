observer:
  eigenvalues: {a: 1}
