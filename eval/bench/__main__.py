"""``python -m eval.bench``."""

from . import main

raise SystemExit(main())
