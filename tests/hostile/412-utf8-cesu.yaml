name: í ½í¸€
