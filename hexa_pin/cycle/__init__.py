"""The cycle stage: a pick-and-place task (`task`), its C² path (`path`), the time-optimal
motion along it (`topp`, TOPP-RA), the cycle time (`timing`) and its RMS torque (`rms`)."""
