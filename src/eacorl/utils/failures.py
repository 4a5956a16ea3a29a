"""The error of a batch of jobs some of which failed (eacorl.compare.jobs runs them): here, below every
layer that runs jobs, so that the command line catches it without importing them."""

from __future__ import annotations


class JobsFailed(RuntimeError):
    """Some jobs of a batch failed and every other one finished: one line, each failed job by its label and
    its error's first line (a worker's traceback stays in its log). Every run folder keeps what it committed,
    so the same command retries the failed jobs and skips the finished ones."""

    def __init__(self, what: str, failures: list[tuple[str, BaseException]]) -> None:
        self.failures = failures
        reasons = "; ".join(f"{label}: {first_line(err)}" for label, err in failures)
        super().__init__(
            f"{len(failures)} {what} failed ({reasons}); the rest finished, and the same command retries "
            "the failed ones"
        )


def first_line(err: BaseException) -> str:
    # A Ray task's error carries the job's own exception (its cause), whose text is one line more often
    # than the RayTaskError's, which starts with the remote traceback.
    cause = getattr(err, "cause", None)
    shown = cause if isinstance(cause, BaseException) else err
    lines = [line.strip() for line in str(shown).splitlines() if line.strip()]
    return f"{type(shown).__name__}: {lines[0]}" if lines else type(shown).__name__
