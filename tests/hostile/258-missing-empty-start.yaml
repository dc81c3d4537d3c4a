start:
