duration: &d 30
gravity: *d
