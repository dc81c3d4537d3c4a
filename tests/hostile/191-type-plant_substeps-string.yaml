plant:
  substeps: ten
