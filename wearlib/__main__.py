"""``python -m wearlib`` runs the command-line interface."""

from wearlib.cli import main

raise SystemExit(main())
