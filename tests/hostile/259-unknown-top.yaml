Vehicle: {}
