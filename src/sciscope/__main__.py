"""``python -m sciscope demo`` / ``python -m sciscope view FILE...``."""

from .cli import main

if __name__ == "__main__":
    raise SystemExit(main())
