"""Scenario files and what runs them: schema, runner, compare, sweep, report, CLI."""
