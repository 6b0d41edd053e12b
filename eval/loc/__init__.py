"""Loss-of-control evaluation: drivers side by side over a grid or a named set of
conditions (``python -m eval.loc``)."""
