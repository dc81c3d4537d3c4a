forest:
  corridor_segments: 1e3
