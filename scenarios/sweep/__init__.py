"""Parameter sweeps: the grid of runs, their execution on processes or Dask, the results
tables and ``sweep.html``."""
