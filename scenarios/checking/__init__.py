"""The checks of a scenario: physical cross-checks, error paths and did-you-mean, robots'
common errors, disk geometry, path crossings.
"""
