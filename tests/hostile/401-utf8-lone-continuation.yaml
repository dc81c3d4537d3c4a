name: €
