"""The lowest layer: checks, geometry, random streams, atomic files, the code version."""
