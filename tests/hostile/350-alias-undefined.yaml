duration: *nothing
