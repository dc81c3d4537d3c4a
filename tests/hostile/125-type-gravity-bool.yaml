gravity: true
