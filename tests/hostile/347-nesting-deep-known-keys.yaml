controller:
  weights:
    input:
      a:
        b:
          c: 1
