"""The safe-pace envelope: the highest pace at which each driver stays safe, per
condition, as the bracket its episodes support (``python -m eval.envelope``)."""
