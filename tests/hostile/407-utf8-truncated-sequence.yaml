name: â‚
