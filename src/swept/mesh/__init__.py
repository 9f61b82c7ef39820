"""Meshes of strata: tessellation to a chordal tolerance."""
