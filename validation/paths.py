"""Where things are: the repository, its shipped scenarios and the default output folders."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
DOCS = ROOT / "docs"
QUICK_OUT = ROOT / "build/validation-quick"
