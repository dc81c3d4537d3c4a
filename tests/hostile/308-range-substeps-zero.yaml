plant:
  substeps: 0
