duration: null
