"""Files in and out: model lookup by name, paths told to the user, safe output files, untrusted numbers."""
