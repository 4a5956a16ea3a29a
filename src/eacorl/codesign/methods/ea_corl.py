"""EA-CoRL (SPEC.md section 1): continuous adaptation, the rule Method itself states."""

from eacorl.codesign.methods.base import Method


class EaCorl(Method):
    """Base policy on generation 1's designs; each later generation fine-tunes pi*, which it replaces
    when J* improves."""

    label = "EA-CoRL"
    color = "tab:blue"
    marker = "*"
