name: &
