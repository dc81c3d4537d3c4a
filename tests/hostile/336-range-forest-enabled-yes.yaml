forest:
  enabled: yes
