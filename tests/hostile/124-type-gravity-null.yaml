gravity: null
