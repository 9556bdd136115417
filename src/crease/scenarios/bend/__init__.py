"""The bent block whose inner face creases (``crease bend``)."""
