"""Step 3 of the pipeline: quasi-static displacement of the fluids (primary drainage)."""
