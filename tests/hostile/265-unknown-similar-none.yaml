zzzzzzzz: 1
