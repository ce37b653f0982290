"""Running one trial: a world, its controllers and cameras, tick by tick, into a Trace."""
