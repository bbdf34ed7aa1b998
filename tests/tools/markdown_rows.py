"""Shared by the tools' tests: reading the Markdown tables the tools print."""


def row(out, first):
    """The cells after the first of the table row whose first cell is `first`."""
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells[0] == first:
            return cells[1:]
    raise AssertionError(f"no row {first} in:\n{out}")
