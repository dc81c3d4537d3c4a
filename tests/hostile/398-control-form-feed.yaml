name: x
