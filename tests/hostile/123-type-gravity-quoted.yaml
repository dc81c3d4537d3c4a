gravity: "1.5"
