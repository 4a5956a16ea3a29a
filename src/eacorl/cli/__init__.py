"""The `eacorl` command line."""
