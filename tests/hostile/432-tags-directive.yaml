%TAG !q! tag:quadmpc:
---
name: !q!x y
