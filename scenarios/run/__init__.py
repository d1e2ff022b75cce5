"""Running a scenario: the control bank (bank), one step (simulation), the sensors
(sensing), the run directory (runner) and reading it back (recording)."""
