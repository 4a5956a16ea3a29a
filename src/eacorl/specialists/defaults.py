"""The specialists' defaults, apart from the machinery (eacorl.specialists.api), so that the command line
reads them without importing it."""

DEFAULT_SEEDS = 3  # specialist seeds, as compare's default
