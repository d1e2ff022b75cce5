"""Running a scenario: the controller bank (fleet), one step (simulation), the run
directory (runner) and reading it back (recording)."""
