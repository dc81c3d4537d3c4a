name: !!binary aGVsbG8=
