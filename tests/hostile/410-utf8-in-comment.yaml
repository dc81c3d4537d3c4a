# þþ
name: x
