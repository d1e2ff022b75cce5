"""The analytic-vs-engine cross-check behind ``robotarena compare``: the runs per dt,
the continuous-time model, its plots and its report."""
