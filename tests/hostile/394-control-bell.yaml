name: ab
