gravity: fast
