forest:
  corridor_segments: 0
