import os

# numba's default OpenMP layer stalls every parallel step (about 10 ms at any batch
# size, measured) when the two cores are shared with another process, as on our
# machines with a training run; the workqueue layer scales with the batch. Results
# do not depend on it (vehicles are independent). Set NUMBA_THREADING_LAYER to override.
os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")

from .cli import main  # noqa: E402

raise SystemExit(main())
