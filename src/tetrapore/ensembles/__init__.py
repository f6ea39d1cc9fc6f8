"""Ensembles: the whole pipeline (packing, network, displacement) over many
random packings of one case, on local processes or a Dask cluster, with the
aggregate curves and the report figures. It sits above the steps it runs."""

from tetrapore.ensembles.report import write_figures
from tetrapore.ensembles.runner import EnsembleResult, ensemble
from tetrapore.ensembles.size_study import SizeStudyResult, size_study

__all__ = ["EnsembleResult", "SizeStudyResult", "ensemble", "size_study", "write_figures"]
