"""The `train` command (`python -m qlearn_helpers train`) and what it promises about faults: checks
before training, atomic files in a run folder, signals, W&B behind one switch. Imports the core and
course/ only."""
