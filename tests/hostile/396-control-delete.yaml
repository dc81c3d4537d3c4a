name: ab
