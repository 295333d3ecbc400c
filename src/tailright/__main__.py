"""``python -m tailright``: the same as the ``tailright`` console script."""

from tailright.cli import entry

if __name__ == "__main__":
    entry()
