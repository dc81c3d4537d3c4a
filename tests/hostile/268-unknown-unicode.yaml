véhicle: {}
