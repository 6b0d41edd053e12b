import os

# as eval.loc's: numba's workqueue threading layer, which scales with the batch on a
# shared machine where the OpenMP layer stalls (results do not depend on it)
os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")

from .cli import main  # noqa: E402

raise SystemExit(main())
