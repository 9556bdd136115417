"""The finite-element core shared by every scenario: Newton with borders, (more to come)."""
