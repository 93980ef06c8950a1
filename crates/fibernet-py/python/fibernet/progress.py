"""Progress of a solve: a tqdm bar where tqdm is installed (``tqdm.auto``:
a widget in Jupyter, a bar in a terminal), else one line per step on
stderr (rewritten in place in a terminal)."""

from __future__ import annotations

import sys
from typing import Any, Callable, Dict, Optional

StepCallback = Callable[[Dict[str, Any]], None]


class _Lines:
    def __init__(self, label: str, total: int) -> None:
        self.label = label
        self.total = total
        self.tty = sys.stderr.isatty()

    def __call__(self, step: Dict[str, Any]) -> None:
        text = (
            f"{self.label}: step {step['step']}/{self.total}  "
            f"{step['load_name']} {step['load']:.4f}  {step['method']} "
            f"{step['iterations']} it  residual {step['residual']:.1e}"
        )
        if self.tty:
            end = "\n" if step["step"] >= self.total else ""
            sys.stderr.write("\r" + text + end)
        else:
            sys.stderr.write(text + "\n")
        sys.stderr.flush()

    def close(self) -> None:
        if self.tty:
            sys.stderr.write("\n")
            sys.stderr.flush()


class _Bar:
    def __init__(self, label: str, total: int) -> None:
        from tqdm.auto import tqdm

        self.bar = tqdm(total=total, desc=label, unit="step")

    def __call__(self, step: Dict[str, Any]) -> None:
        self.bar.set_postfix(
            {step["load_name"]: f"{step['load']:.4f}", "it": step["iterations"]},
            refresh=False,
        )
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def reporter(progress: Any, label: str, total: int) -> Optional[Any]:
    """The step callback for ``solve(progress=...)``: ``True`` a bar (or
    lines), ``False``/``None`` nothing, a callable itself."""
    if progress is None or progress is False:
        return None
    if callable(progress):
        return progress
    try:
        return _Bar(label, total)
    except ImportError:
        return _Lines(label, total)
