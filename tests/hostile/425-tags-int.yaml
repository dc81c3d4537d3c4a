seed: !!int 7
