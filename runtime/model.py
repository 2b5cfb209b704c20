"""Load a generated model: check its manifest, compile its C on first use, fall back to CasADi's
serialized functions. Never imports SymPy or the derivation.

The compiled library is cached under ``$LZEEBE_CACHE`` (default ``~/.cache/lzeebe``) in a folder
named by the hash of the manifest, so a regenerated model never reuses a stale binary.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from lzeebe.manifest import (
    DERIVATION_DIR,
    GENERATED_DIR,
    MANIFEST_NAME,
    derivation_hash,
    sha256_bytes,
    sha256_file,
)

FORMS = ("quaternion", "euler")


class ModelError(Exception):
    """generated/ does not fit what was asked for; the message says how to fix it."""


def _cache_root() -> Path:
    return Path(os.environ.get("LZEEBE_CACHE", Path.home() / ".cache" / "lzeebe"))


def read_manifest(folder: Path) -> dict:
    path = folder / MANIFEST_NAME
    if not path.exists():
        raise ModelError(f"{path}: missing. Run `lzeebe derive` to regenerate generated/.")
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ModelError(f"{path}: not valid JSON ({exc}). Run `lzeebe derive`.") from None


def check_manifest(folder: Path, manifest: dict, n_booms: int) -> None:
    """Refuse a generated model that does not fit: boom count, CasADi version, hashes."""
    problems = []
    fix = "run `lzeebe derive` (or `make derive`) to regenerate generated/"
    if manifest.get("model", {}).get("n_booms") != n_booms:
        problems.append(
            f"it is for {manifest.get('model', {}).get('n_booms')} booms, not {n_booms}"
        )
    made = manifest.get("versions", {}).get("casadi", "?")
    if made.split(".")[:2] != ca.__version__.split(".")[:2]:
        problems.append(f"it was made with CasADi {made}, this is CasADi {ca.__version__}")
    for name, digest in manifest.get("files", {}).items():
        path = folder / name
        if not path.exists():
            problems.append(f"{name} is missing")
        elif sha256_file(path) != digest:
            problems.append(f"{name} was changed after it was generated")
    if DERIVATION_DIR.is_dir():
        if derivation_hash(manifest.get("model", {})) != manifest.get("derivation_hash"):
            problems.append("derivation/ has changed since it was generated (stale equations)")
    if problems:
        raise ModelError(
            f"{folder}: cannot use this generated model: "
            + "; ".join(problems)
            + f". To fix: {fix}."
        )


def _compile(source: Path, target: Path) -> bool:
    cc = shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")
    if cc is None:
        return False
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=target.parent) as tmp:
        tmp_so = Path(tmp) / target.name
        cmd = [cc, "-O2", "-shared", "-fPIC", str(source), "-o", str(tmp_so), "-lm"]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            return False
        os.replace(tmp_so, target)
    return True


@dataclass
class GeneratedModel:
    """The generated functions of one model and attitude form, and their order of things."""

    folder: Path
    manifest: dict
    form: str
    backend: str  # "compiled" or "serialized"
    functions: dict = field(default_factory=dict)

    @property
    def n_booms(self) -> int:
        return self.manifest["model"]["n_booms"]

    @property
    def states(self) -> list[str]:
        return self.manifest["forms"][self.form]["states"]

    @property
    def parameters(self) -> list[str]:
        return [p["name"] for p in self.manifest["parameters"]]

    @property
    def nx(self) -> int:
        return len(self.states)

    def __getitem__(self, key) -> ca.Function:
        return self.functions[key]

    def call(self, key, *args):
        """Evaluate a function numerically; one output → ndarray, several → tuple of them."""
        out = self.functions[key](*args)
        if isinstance(out, (list, tuple)):
            return tuple(np.array(o) for o in out)
        return np.array(out)


def model_folder(n_booms: int, generated_dir: Path = GENERATED_DIR) -> Path:
    folder = Path(generated_dir) / f"booms{n_booms}"
    if not folder.is_dir():
        have = sorted(p.name for p in Path(generated_dir).glob("booms*") if p.is_dir())
        raise ModelError(
            f"no generated model for {n_booms} booms: {folder} does not exist (generated/ has "
            f"{', '.join(have) or 'none'}). Generate it with `lzeebe derive --booms {n_booms}`."
        )
    return folder


def load_model(
    n_booms: int,
    form: str = "quaternion",
    backend: str = "auto",
    generated_dir: Path = GENERATED_DIR,
    keys=None,
) -> GeneratedModel:
    """The generated model for ``n_booms`` in attitude form ``form``.

    backend: "auto" (compiled C where a C compiler exists, else serialized), "compiled" or
    "serialized". keys: which functions to load (default: all of the form).
    """
    if form not in FORMS:
        raise ModelError(f"attitude form {form!r}: expected one of {', '.join(FORMS)}")
    folder = model_folder(n_booms, generated_dir)
    manifest = read_manifest(folder)
    check_manifest(folder, manifest, n_booms)
    entries = manifest["forms"][form]["functions"]
    keys = list(entries) if keys is None else list(keys)
    funcs, used = {}, "serialized"
    if backend in ("auto", "compiled"):
        tag = sha256_bytes((folder / MANIFEST_NAME).read_bytes())[:16]
        libs = {}
        for lib, src in manifest["c_sources"].items():
            so = _cache_root() / tag / (Path(src).stem + ".so")
            if not so.exists() and not _compile(folder / src, so):
                libs = None
                break
            libs[lib] = so
        if libs:
            try:
                for key in keys:
                    lib = str(libs[entries[key]["library"]])
                    funcs[key] = ca.external(entries[key]["name"], lib)
                used = "compiled"
            except RuntimeError:  # a cached library that does not load: use the serialized form
                if backend == "compiled":
                    raise
                funcs = {}
        elif backend == "compiled":
            raise ModelError(
                f"no working C compiler (cc/gcc): cannot compile {folder}; use backend='serialized'"
            )
    if not funcs:
        for key in keys:
            funcs[key] = ca.Function.load(str(folder / entries[key]["file"]))
    return GeneratedModel(folder, manifest, form, used, funcs)


def ode_function(model: GeneratedModel) -> ca.Function:
    """f(x, t, p, ν) with its Jacobian supplied from the generated ∂f/∂x (for CVODES).

    CasADi's canonical Jacobian has blocks for every input: ∂f/∂x, ∂f/∂t and ∂f/∂ν come from the
    generated functions; ∂f/∂p is given as structurally zero since no run asks for parameter
    sensitivities (it would be wrong for that use).
    """
    nx, npar = model.nx, len(model.parameters)
    x = ca.MX.sym("x", nx)
    t = ca.MX.sym("t")
    p = ca.MX.sym("p", npar)
    nu = ca.MX.sym("nu")
    out = ca.MX.sym("out_xdot", nx)
    dfdt, dfdnu = model["jac_f_tnu"](x, t, p, nu)
    jac = ca.Function(
        "jac_ode",
        [x, t, p, nu, out],
        [model["jac_f_x"](x, t, p, nu), dfdt, ca.MX(nx, npar), dfdnu],
        ["x", "t", "p", "nu", "out_xdot"],
        ["jac_xdot_x", "jac_xdot_t", "jac_xdot_p", "jac_xdot_nu"],
    )
    return ca.Function(
        "ode",
        [x, t, p, nu],
        [model["f"](x, t, p, nu)],
        ["x", "t", "p", "nu"],
        ["xdot"],
        {"custom_jacobian": jac, "jac_penalty": 0},
    )
