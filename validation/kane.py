"""Check 3: the independent sympy.physics.mechanics (Kane) derivation, cited.

Its pytest file is run in a subprocess and its printed agreement figures are read back; this
package itself never imports SymPy.
"""

from __future__ import annotations

import re
import subprocess
import sys
import time
from dataclasses import dataclass

from .paths import ROOT
from .report import Context, Row, Section, table, verdict

TITLE = "3. Independent derivation"
ANCHOR = "3-independent-derivation"
INDEPENDENT_TEST = "tests/derivation/test_independent_mechanics.py"

AGREE = r"n=(\d) hub=(\w+): max rel\. diff mass ([\d.e+-]+), forcing ([\d.e+-]+)"
TEETH = r"(\w+): rel\. diff mass ([\d.e+-]+), forcing ([\d.e+-]+)"


@dataclass(frozen=True)
class KaneFigures:
    """The figures of check 3: the pytest run and what it printed."""

    cmd: list[str]
    returncode: int
    stdout: str
    stderr: str
    wall: float
    final: str  # pytest's result line
    agree: list[tuple[str, ...]]  # (booms, hub model, rel. diff [A], rel. diff {X})
    teeth: list[tuple[str, ...]]  # (mutation, rel. diff [A], rel. diff {X})

    @property
    def ok(self) -> bool:
        """Criterion 3: every test passes."""
        return self.returncode == 0 and "failed" not in self.final and "error" not in self.final

    @property
    def worst(self) -> float:
        """The largest relative difference of [A] or {X} over all model variants."""
        return max((max(float(a[2]), float(a[3])) for a in self.agree), default=float("nan"))


def command(quick: bool) -> list[str]:
    """The pytest command line (slow cases deselected when quick)."""
    cmd = [sys.executable, "-m", "pytest", "-q", "-s", "-p", "no:cacheprovider", INDEPENDENT_TEST]
    if quick:
        cmd[4:4] = ["-m", "not slow"]
    return cmd


def result_line(stdout: str) -> str:
    """pytest's final 'N passed …' line, stripped of its '=' frame."""
    lines = [ln for ln in stdout.splitlines() if ln.strip()]
    final = next(
        (ln for ln in reversed(lines) if re.search(r"\d+ (passed|failed|error)", ln)),
        lines[-1] if lines else "(no output)",
    )
    return final.strip("= ").strip()


def compute(ctx: Context) -> KaneFigures:
    """Run the independent test file and parse its agreement and mutation figures."""
    cmd = command(ctx.quick)
    w0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - w0
    teeth = [t for t in re.findall(TEETH, proc.stdout) if not t[0].startswith("hub")]
    return KaneFigures(
        cmd,
        proc.returncode,
        proc.stdout,
        proc.stderr,
        wall,
        result_line(proc.stdout),
        re.findall(AGREE, proc.stdout),
        teeth,
    )


def plot(ctx: Context, f: KaneFigures) -> None:
    """Check 3 has no figure: its evidence is the test run."""


def rows(f: KaneFigures) -> list[Row]:
    """The summary row 3."""
    return [
        Row(
            "3 independent Kane derivation",
            "pytest passes; [A], {X} agree < 1e-10",
            f"{f.final}; max rel. diff {f.worst:.1e}",
            f.ok,
        )
    ]


def _intro(ctx: Context, f: KaneFigures) -> list[str]:
    """What the test file does, the command, and its result line."""
    shown = " ".join(c if " " not in c else f"'{c}'" for c in f.cmd[1:])
    return [
        f"`{INDEPENDENT_TEST}` rebuilds the model with `sympy.physics.mechanics.KanesMethod`",
        "from particles, a rigid hub, the tidal gravity force, internal elastic and damping",
        "forces and the radiation forces at the tips, without anything from `derivation/`;",
        "it compares Kane's mass matrix and forcing with the project's [A] and {X} (Eqs. 59–61)",
        "at random states and parameters (radiation and damping included), with booms at the",
        "report's angles, at random azimuths in the plane, at random azimuths and elevations",
        "and, for four booms, at the corners of a regular tetrahedron; it also compares the",
        "shipped generated four-boom f of non-planar designs with Kane's M⁻¹·forcing, and",
        "checks that deliberate mistakes in the Kane model are detected (among them w_i taken",
        "along z whatever the boom's elevation). This script runs it in a subprocess (it never",
        "imports SymPy itself):",
        "",
        "```",
        f"python {shown}",
        "```",
        "",
        f"Result line: `{f.final}` (exit code {f.returncode}, wall {f.wall:.1f} s"
        + (", slow cases deselected (--quick)" if ctx.quick else "")
        + ").",
        "",
    ]


def _tables(f: KaneFigures) -> list[str]:
    """The agreement table and the table of deliberate mistakes, where printed."""
    lines = []
    if f.agree:
        lines += table(
            ["booms", "hub model", "max rel. diff [A]", "max rel. diff {X}"],
            [[a[0], a[1], a[2], a[3]] for a in f.agree],
        )
    if f.teeth:
        lines += [
            "Deliberate mistakes (each must give a difference > 1e-4):",
            "",
            *table(
                ["mutation", "rel. diff [A]", "rel. diff {X}"],
                [[t[0], t[1], t[2]] for t in f.teeth],
            ),
        ]
    return lines


def _failure(f: KaneFigures) -> list[str]:
    """The tail of pytest's output when the check fails (else nothing)."""
    if f.ok:
        return []
    tail = "\n".join(f.stdout.splitlines()[-30:] + f.stderr.splitlines()[-10:])
    return ["```", tail, "```", ""]


def render(ctx: Context, f: KaneFigures) -> Section:
    """Section 3: row 3, the command, the agreement and mutation tables."""
    sec = Section(TITLE, ANCHOR, rows(f))
    sec.add(*_intro(ctx, f), *_tables(f))
    sec.add(f"Criterion: all tests pass (agreement tolerance 1e-10): {verdict(f.ok)}.", "")
    sec.add(*_failure(f))
    return sec
