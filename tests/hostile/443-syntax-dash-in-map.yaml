name: a
- b
