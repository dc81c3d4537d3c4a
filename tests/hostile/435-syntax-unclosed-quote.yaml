name: "abc
