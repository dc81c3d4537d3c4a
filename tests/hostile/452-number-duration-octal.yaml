duration: 0o17
