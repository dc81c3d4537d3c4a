name: `x`
