name: &a [x, x]
seed: [*a, *a, *a, *a, *a, *a, *a, *a, *a]
