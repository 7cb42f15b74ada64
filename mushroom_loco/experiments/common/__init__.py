"""What every study shares: the run folder and epoch loop (``runner``), hyper-parameter options,
the command line of an experiment function, the trainers, style rewards and the train/eval env
pair a study declares."""
