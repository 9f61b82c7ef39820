"""Triangle meshes swept by rigid motions of one parameter, exactly and certified.

A closed, outward mesh K (an STL, OBJ, PLY, OFF or GLB file) moved by screws of constant
twist (a rotation, a translation or a screw of the spec, or the screw between each pair of
keyframes) sweeps ``K(0) ∪ ⋃ sweep(face parts moving outward)``: each face is cut along its
fold line into the part whose points move out of K, that part times its time range is
meshed as a closed surface, and all are united once (docs/meshes.md).

- :mod:`.screw`: a constant-twist segment, its poses, Chasles' screw between two poses;
- :mod:`.motion`: the spec's motions or a keyframe file -> segments;
- :mod:`.sampling`: any motion of one parameter cut into screws within a bound;
- :mod:`.trajectory`: an arm's link meshes along a joint trajectory, sampled so;
- :mod:`.sampled`: a mesh moved by a Python function of time, sampled so;
- :mod:`.faces`: the parts of the faces that move outward, cut conformingly along folds;
- :mod:`.pieces`: those parts times a time range, as closed outward meshes;
- :mod:`.assembly`: the time grids, the pieces, their union on two grids (Richardson);
- :mod:`.membership`: the independent test, a branch and bound over the time;
- :mod:`.job`: what a spec with ``[entity] type = "mesh"`` loads into;
- :mod:`.solve`: the solid built and certified, as a result that reports and saves itself.
"""
