name: [31mred
