"""A SeLRoS plugin distribution made from the template."""
