name: À¯
