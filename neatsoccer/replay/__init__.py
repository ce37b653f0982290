"""Replays: trials re-played from genome files into MP4 videos or GIFs."""
