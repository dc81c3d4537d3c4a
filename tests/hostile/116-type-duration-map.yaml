duration: {a: 1}
