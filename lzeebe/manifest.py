"""What both layers agree on about generated/: where it is, and how its hashes are taken.

Imported by the derivation (which writes the manifest) and by the runtime (which checks it);
it imports neither SymPy nor CasADi.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
GENERATED_DIR = REPO_ROOT / "generated"
DERIVATION_DIR = REPO_ROOT / "derivation"
MANIFEST_NAME = "manifest.json"


def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def sha256_file(path: Path) -> str:
    return sha256_bytes(Path(path).read_bytes())


# Modules that only write or check the audit (generated/derivation.md): `lzeebe derive --check`
# covers them; they do not change the equations, so the runtime's staleness check skips them.
AUDIT_ONLY = ("audit.py", "report_forms.py")


def derivation_hash(model: dict, derivation_dir: Path = DERIVATION_DIR) -> str:
    """Hash of the derivation's inputs (the model description) and of the code that makes the
    equations and the generated functions (derivation/*.py but the audit-only modules)."""
    h = hashlib.sha256(json.dumps(model, sort_keys=True).encode())
    for src in sorted(Path(derivation_dir).glob("*.py")):
        if src.name in AUDIT_ONLY:
            continue
        h.update(src.name.encode() + b"\0" + src.read_bytes() + b"\0")
    return h.hexdigest()


def dumps(obj) -> str:
    """The one JSON layout of generated files (stable key order, for byte-identical output)."""
    return json.dumps(obj, indent=2, sort_keys=True, ensure_ascii=False) + "\n"
