plant:
  substeps: 1e3
