"""Checks in continuous integration: expectations, the project's model list and the pytest plugin."""
