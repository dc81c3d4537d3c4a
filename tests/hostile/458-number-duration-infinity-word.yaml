duration: Infinity
