name: "a\nb"
