"""The compressed block with an equilibrium crease on its surface (``crease fold``)."""
