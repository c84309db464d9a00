"""One module per ``varteng`` subcommand; each has ``register(subparsers)`` and sets ``func``."""
