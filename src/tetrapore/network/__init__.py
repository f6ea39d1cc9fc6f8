"""Step 2 of the pipeline: the pore network of the regular triangulation."""
