name: 'abc
