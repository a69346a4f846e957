"""What the scenes share: checks, binned profiles, figure stamps, engine options, the state cache."""
