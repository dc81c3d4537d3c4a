duration: -30
