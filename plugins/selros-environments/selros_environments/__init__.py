"""SeLRoS environments: ProcTHOR houses, an embedded home simulator and visibility-based observations."""
