"""Workspace maps: grids and scattered samples classified, on one core or a Dask cluster, and their files."""
