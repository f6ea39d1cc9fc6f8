"""Step 4 of the pipeline: ensembles, figures and ParaView files."""

from tetrapore.results import figures, slices, vtk  # noqa: F401
