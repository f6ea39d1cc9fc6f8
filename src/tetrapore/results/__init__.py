"""Step 4 of the pipeline: ensembles, figures and ParaView files."""
