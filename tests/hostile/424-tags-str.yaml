duration: !!str 30
