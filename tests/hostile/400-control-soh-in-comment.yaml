# 
name: x
