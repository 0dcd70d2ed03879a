"""`python -m afford.cli` runs the afford command line."""

from afford.cli import main

main()
