"""The report of one run folder or a comparison folder: PNG figures and report.md."""
