seed: 1
duration: 5
seed: 2
