plant:
  substeps: 1.5
