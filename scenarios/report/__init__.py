"""Pictures of a recorded run: ``report.html`` (page, plots, HTML builders), frames and
video re-rendered from the run directory (frames, writers)."""
