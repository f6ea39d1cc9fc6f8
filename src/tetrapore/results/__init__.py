"""Step 4 of the pipeline: figures, slices and ParaView files of the results.

The writers take arrays (and the network they belong to); the results of the
displacements keep the convenience methods that call them.
"""

from tetrapore.results import figures, slices, vtk  # noqa: F401
