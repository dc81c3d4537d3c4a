seed: ten
