"""Pictures of runs and genomes: fitness plots, the CIAO tournament, network diagrams."""
