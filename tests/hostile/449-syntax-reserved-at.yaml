name: @x
