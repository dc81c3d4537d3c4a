duration: 3
"duration": 4
