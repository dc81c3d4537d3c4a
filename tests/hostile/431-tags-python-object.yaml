name: !!python/object:os.system rm
