"""Co-evolution: two neat-python populations, opponent sampling, backends, checkpoint/resume."""
