n√me: x
