"""The furrow: a gel slab whose free surface is pulled in by a deflating liquid inclusion."""
