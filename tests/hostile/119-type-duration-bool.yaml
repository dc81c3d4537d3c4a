duration: true
