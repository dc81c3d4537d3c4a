name: x
â