"""Meshes and solids: strata tessellated to a chordal tolerance, the solid builders (the
regions of Q's 3-faces, stage by stage, the hull, the envelope of the grazing curves), the
membership test and the certification."""
