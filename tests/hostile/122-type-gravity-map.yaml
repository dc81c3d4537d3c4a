gravity: {a: 1}
