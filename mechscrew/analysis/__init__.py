"""The analysis: the one pipeline, the check at a pose, nearness, actuation, samples, sweeps, transitions, maps."""
