"""The ``lzeebe`` command: derive, simulate, linearize.

``simulate`` and ``linearize`` run on what generated/ holds and never import SymPy; ``derive``
loads the derivation only when asked.
"""

from __future__ import annotations

import argparse
import sys


def _derive(args) -> int:
    from lzeebe.derivation import generate
    from lzeebe.manifest import GENERATED_DIR

    if args.check:
        problems = generate.check(GENERATED_DIR)
        if problems:
            print(
                "lzeebe derive --check: generated/ does not match a fresh derivation:",
                file=sys.stderr,
            )
            for p in problems:
                print(f"  - {p}", file=sys.stderr)
            print("Run `lzeebe derive` (or `make derive`) and commit generated/.", file=sys.stderr)
            return 1
        print("generated/ matches a fresh derivation.")
        return 0
    if args.report:
        for path in generate.write_reports(GENERATED_DIR):
            print(f"wrote {path}")
        return 0
    models = None
    if args.booms:
        from lzeebe.derivation.model import ModelDescription

        models = generate.models_in(GENERATED_DIR) + tuple(
            ModelDescription(n_booms=n) for n in args.booms
        )
        models = tuple({m.n_booms: m for m in models}.values())
    files = generate.regenerate(GENERATED_DIR, models)
    print(f"wrote {len(files)} files under {GENERATED_DIR}")
    return 0


def _simulate(args) -> int:
    from lzeebe.runtime.simulate import run_command

    return run_command(args)


def _linearize(args) -> int:
    from lzeebe.runtime.linearize import run_command

    return run_command(args)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="lzeebe", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    d = sub.add_parser("derive", help="derive the equations and regenerate generated/")
    d.add_argument(
        "--check", action="store_true", help="fail if generated/ differs from a fresh derivation"
    )
    d.add_argument(
        "--report", action="store_true", help="write only the audit, generated/derivation.md"
    )
    d.add_argument(
        "--booms",
        type=int,
        nargs="+",
        metavar="N",
        help="also generate the model for N booms (generated/boomsN)",
    )
    d.set_defaults(func=_derive)
    s = sub.add_parser("simulate", help="integrate a scenario")
    s.add_argument("scenario", help="scenario TOML file")
    s.add_argument("--out", help="output folder (default runs/<name>)")
    s.add_argument("--orbits", type=float, help="override run.orbits")
    s.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help="override a scenario key (repeatable)",
    )
    s.add_argument("--quiet", action="store_true", help="no progress bar, no chatter")
    s.set_defaults(func=_simulate)
    lin = sub.add_parser("linearize", help="frequencies about the gravity-gradient equilibrium")
    lin.add_argument("scenario", help="scenario TOML file")
    lin.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    lin.add_argument("--json", help="also write the result to this JSON file")
    lin.set_defaults(func=_linearize)
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        code = args.func(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        code = 130
    sys.exit(code)
