"""What the plot scripts read: the folder argument and its files.

Each plot script takes one folder; a file that cannot be read, a table
without rows or a field missing ends the script with one line naming the
file or the field (exit 1), a wrong command line with its usage (exit 2).
"""
import csv
import json
import sys
from pathlib import Path


class PlotInputError(Exception):
    """A file the script needs cannot be used; the message names it."""


def folder(prog, argv):
    """The folder of `prog DIR`, or None after printing the usage."""
    if len(argv) != 2:
        print(f"usage: {prog} DIR", file=sys.stderr)
        return None
    return Path(argv[1])


def read_rows(path):
    """The rows of the CSV file at path (a list of dicts, at least one)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise PlotInputError(f"{path}: {e.strerror}") from e
    except (ValueError, csv.Error) as e:
        raise PlotInputError(f"{path}: {e}") from e
    if not rows:
        raise PlotInputError(f"{path} has no rows")
    return rows


def read_json(path):
    """The JSON document at path."""
    try:
        return json.loads(Path(path).read_text())
    except OSError as e:
        raise PlotInputError(f"{path}: {e.strerror}") from e
    except ValueError as e:
        raise PlotInputError(f"{path}: {e}") from e


def run(prog, argv, plot):
    """Calls plot(out) for `prog DIR`; its PlotInputError is one line, exit 1."""
    out = folder(prog, argv)
    if out is None:
        return 2
    try:
        return plot(out)
    except PlotInputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 1
    except KeyError as e:  # a table or document without a field the figure needs
        print(f"{prog}: error: {out}: its files have no field {e}", file=sys.stderr)
        return 1
