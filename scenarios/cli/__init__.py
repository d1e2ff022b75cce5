"""The ``robotarena`` command line (typer): ``main`` assembles one module per command."""
