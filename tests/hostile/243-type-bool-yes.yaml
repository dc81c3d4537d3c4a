controller:
  tilt_compensation: yes
