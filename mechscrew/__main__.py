"""``python -m mechscrew``: the command line (:func:`mechscrew.cli.main.main_entry`)."""

from mechscrew.cli.main import main_entry

main_entry()
