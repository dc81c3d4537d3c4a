forest:
  corridor_segments: 1.5
