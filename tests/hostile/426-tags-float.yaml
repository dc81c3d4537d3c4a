duration: !!float 30
