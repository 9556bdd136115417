"""The fold T-C of a crease: its position, length and the fields at its two ends, in any scenario."""
