vehicle:
	mass: 1
