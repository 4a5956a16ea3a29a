"""Robots shipped with eacorl: each folder holds an MJCF model and its design map."""
