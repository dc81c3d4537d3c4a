{duration: 3}: x
