plant:
  substeps: 0x10
