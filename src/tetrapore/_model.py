"""The revision of tetrapore's model: what a run's numbers depend on beyond its case.

An ensemble resumes from the runs already in its folder. A run made by code
that gives other numbers for the same case (a physics, geometry or solver
change) must not be mixed with new ones: each run records MODEL_REVISION,
and a run of another revision is refused with the reason. Bump it in any
change that moves the numbers of a run.

History: 1, every run before the field existed; 2, pendular rings at
sphere-wall contacts in the imbibition's ring criterion (residual
non-wetting saturation of the paper's case 0.4425 -> 0.4187); 3, the MS-P
section of a grain exactly tangent to a wall no longer depends on the
facet's vertex order (entry pressures of such throats; grains that press
into the walls, as in DEM packings, are unchanged); 4, the generator
works packings of 50000 spheres or more in the order of a space-filling
curve (another summation order, so other packings of the same statistics;
smaller packings are unchanged bit for bit).
"""

MODEL_REVISION = 4
