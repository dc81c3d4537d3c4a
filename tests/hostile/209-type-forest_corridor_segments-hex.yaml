forest:
  corridor_segments: 0x10
