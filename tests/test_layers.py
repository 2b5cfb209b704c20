"""One-way layers: runtime/ never imports SymPy or derivation/ (it runs on generated/)."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FORBIDDEN = ("sympy", "lzeebe.derivation", "derivation")


def test_runtime_sources_do_not_import_sympy_or_derivation():
    offenders = []
    for src in sorted((ROOT / "runtime").glob("*.py")):
        tree = ast.parse(src.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [("." * node.level) + (node.module or "")]
            for name in names:
                if name.lstrip(".").split(".")[0] in ("sympy", "derivation") or name.startswith(
                    ("lzeebe.derivation", "..derivation")
                ):
                    offenders.append(f"{src.name}: {name}")
    assert offenders == []


def test_importing_the_runtime_loads_no_sympy():
    mods = [p.stem for p in (ROOT / "runtime").glob("*.py") if p.stem != "__init__"]
    code = "import sys\n" + "".join(f"import lzeebe.runtime.{m}\n" for m in mods)
    code += f"bad = [m for m in sys.modules if m.startswith({FORBIDDEN!r})]\nprint(bad)\n"
    code += "import lzeebe.cli\nprint([m for m in sys.modules if m.startswith('sympy')])\n"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split("\n")[:2] == ["[]", "[]"], out.stdout
