"""What the specialist tests share."""

from __future__ import annotations

from pathlib import Path

import pytest

from eacorl.compare import jobs


@pytest.fixture
def resume_calls(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The names of the specialist folders that trained (every one, started or continued, goes through
    `resume`)."""
    calls: list[str] = []
    real = jobs.resume

    def spy(run):
        calls.append(Path(run).name)
        return real(run)

    monkeypatch.setattr(jobs, "resume", spy)
    return calls
