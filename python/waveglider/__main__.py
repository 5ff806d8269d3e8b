"""``python -m waveglider ...``: the command line of :mod:`waveglider.cli`."""

from waveglider.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
