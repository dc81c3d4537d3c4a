---
name: a
---
name: b
