"""Object geometry: part meshes, file I/O, surface sampling, views, SDF grids, inside tests, input checks."""
