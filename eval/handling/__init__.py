"""The handling battery: TOP 02-2-002A manoeuvres per steering system.

``python -m eval.handling``: :mod:`.cli`."""
