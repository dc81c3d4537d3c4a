name: {a: b}
