"""Tests of the urdf_ext modules, one file per module."""
