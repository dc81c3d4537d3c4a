duration: fast
