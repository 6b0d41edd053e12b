"""``python -m eval.paper``."""

from .cli import main

raise SystemExit(main())
