plant:
  substeps: 1001
