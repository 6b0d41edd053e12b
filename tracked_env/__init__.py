"""tracked_env: a Gymnasium environment for handling studies of the CVR(T) tracked vehicle."""

__version__ = "0.1.0"
