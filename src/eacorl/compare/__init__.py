"""Method comparisons: every method x seed as resumable run folders, then sweeps and the report."""
