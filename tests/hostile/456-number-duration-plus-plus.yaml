duration: ++1
