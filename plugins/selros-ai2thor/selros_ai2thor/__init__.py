"""SeLRoS on AI2-THOR: ProcTHOR houses in a real Unity build as a SeLRoS environment, and its metadata as a detector."""
