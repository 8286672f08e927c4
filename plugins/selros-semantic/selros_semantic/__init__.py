"""SeLRoS semantic stage: the hierarchical query labeler and the offline and replay backends."""
