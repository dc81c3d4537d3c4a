forest:
  corridor_segments: ten
