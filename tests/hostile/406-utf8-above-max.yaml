name: ô€€
