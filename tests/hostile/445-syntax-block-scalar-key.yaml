? |
  long key
: 1
