name: !<tag:yaml.org,2002:str> x
