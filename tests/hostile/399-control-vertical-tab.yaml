name: x
