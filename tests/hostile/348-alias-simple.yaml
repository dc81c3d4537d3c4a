vehicle: &v {mass: 1}
controller: *v
