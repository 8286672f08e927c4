"""Dataset readers for SeLRoS: homes to evaluate, each read into a :class:`selros_core.Scene`."""
