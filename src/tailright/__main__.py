"""``python -m tailright``: the same as the ``tailright`` console script."""

from tailright.cli import main

if __name__ == "__main__":
    main()
