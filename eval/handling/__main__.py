"""``python -m eval.handling``."""

from .cli import main

raise SystemExit(main())
