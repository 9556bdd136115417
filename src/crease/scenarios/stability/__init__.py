"""``crease stability``: the flat state of a compressed layer bonded to a rigid base, its linear instability."""
