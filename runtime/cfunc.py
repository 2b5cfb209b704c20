"""Call a generated CasADi C function directly through ctypes.

CasADi's Python call of a compiled ``external`` costs tens of microseconds (argument conversion to
``DM``, dispatch, wrapping the result); the generated C itself takes well under a microsecond for
``f``. :class:`CFunction` binds the exported symbols of CasADi's C API once and calls the function
with preallocated buffers, so one call costs a few microseconds, all of it Python and ctypes.

The C API of a generated function ``name`` (CasADi ≥ 3.5)::

    int name(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem)
    int name_work(casadi_int* sz_arg, casadi_int* sz_res, casadi_int* sz_iw, casadi_int* sz_w)
    casadi_int name_n_in(void), name_n_out(void)
    const casadi_int* name_sparsity_in(casadi_int i), name_sparsity_out(casadi_int i)
    void name_incref(void), name_decref(void); int name_checkout(void); void name_release(int)

``casadi_real`` is ``double``; ``casadi_int`` is ``long long int`` unless the library says
otherwise through its ``<library>_casadi_int_size`` symbol. A sparsity pattern comes in CasADi's
*compact* form: ``[nrow, ncol, 1]`` for a dense matrix, else compressed column storage
``[nrow, ncol, colind[0..ncol], row[0..nnz-1]]`` (``colind[0]`` is 0, so the third entry tells the
two apart).

Inputs must be dense (every input of the generated functions is a dense vector or scalar); a sparse
input is refused when the function is bound. Outputs may be sparse: the nonzeros are scattered
into a dense array of the output's shape (zeros elsewhere), which is what ``np.array`` of CasADi's
result gives. A column-vector output is returned 1-D ``(nrow,)``, any other ``(nrow, ncol)``. Only
the first output is returned (the others are computed into scratch buffers).

A :class:`CFunction` owns one set of work buffers: it is not reentrant (do not share one between
threads). The runtime never imports SymPy or the derivation, and neither does this module.
"""

from __future__ import annotations

import ctypes
import weakref
from pathlib import Path

import numpy as np

__all__ = ["CFunction", "compiled_function", "library_path"]

_DBL = ctypes.c_double
_INT_TYPES = {4: ctypes.c_int32, 8: ctypes.c_int64}


def _optional(lib: ctypes.CDLL, symbol: str):
    try:
        return getattr(lib, symbol)
    except AttributeError:
        return None


class CFunction:
    """A generated CasADi C function called through ctypes (dense inputs, dense or sparse outputs).

    ``CFunction(so_path, name)(*inputs, out=None)``: ``inputs`` are arrays or scalars with as
    many elements as the function's (dense) inputs; matrices are read column-major as CasADi
    does. Returns the first output as a new array, 1-D for a column vector, else
    ``(nrow, ncol)``; with ``out=`` (a float64 array of that shape) the result is written there
    and ``out`` is returned.
    """

    def __init__(self, so_path: Path, name: str):
        self.so_path = Path(so_path)
        self.name = name
        lib = ctypes.CDLL(str(self.so_path))
        self._lib = lib
        try:
            fn = getattr(lib, name)
            work = getattr(lib, name + "_work")
            sp_in = getattr(lib, name + "_sparsity_in")
            sp_out = getattr(lib, name + "_sparsity_out")
        except AttributeError as exc:
            raise AttributeError(f"{self.so_path}: no CasADi function {name!r} ({exc})") from None

        size_fn = _optional(lib, self.so_path.stem + "_casadi_int_size")
        int_size = ctypes.sizeof(ctypes.c_longlong)
        if size_fn is not None:
            size_fn.restype, size_fn.argtypes = ctypes.c_int, []
            int_size = size_fn()
        if int_size not in _INT_TYPES:
            raise ValueError(f"{self.so_path}: unsupported casadi_int of {int_size} bytes")
        cint = _INT_TYPES[int_size]

        for sp in (sp_in, sp_out):
            sp.restype, sp.argtypes = ctypes.POINTER(cint), [cint]
        n_in = self._count(lib, "_n_in", sp_in, cint)
        n_out = self._count(lib, "_n_out", sp_out, cint)

        work.restype = ctypes.c_int
        work.argtypes = [ctypes.POINTER(cint)] * 4
        sz = [cint() for _ in range(4)]
        if work(*[ctypes.byref(v) for v in sz]) != 0:
            raise RuntimeError(f"{name}_work failed")
        sz_arg, sz_res, sz_iw, sz_w = (int(v.value) for v in sz)
        if sz_arg < n_in or sz_res < n_out:
            raise ValueError(f"{name}: work sizes ({sz_arg}, {sz_res}) below n_in/n_out")

        self.sparsity_in = [self._sparsity(sp_in, i) for i in range(n_in)]
        self.sparsity_out = [self._sparsity(sp_out, i) for i in range(n_out)]
        for i, (nrow, ncol, pattern) in enumerate(self.sparsity_in):
            if pattern is not None:
                raise ValueError(
                    f"{name}: input {i} is sparse ({len(pattern[1])} nonzeros in {nrow}×{ncol}); "
                    "CFunction supports dense inputs only"
                )
        self.n_in, self.n_out = n_in, n_out
        self.size_in = [nrow * ncol for nrow, ncol, _ in self.sparsity_in]

        # Buffers: one per input and output (nonzeros), the pointer arrays, iw and w.
        self._in = [np.zeros(n) for n in self.size_in]
        nnz_out = [
            nrow * ncol if pat is None else len(pat[1]) for nrow, ncol, pat in self.sparsity_out
        ]
        self._res = [np.zeros(n) for n in nnz_out]
        self._arg_ptrs = (ctypes.c_void_p * max(sz_arg, 1))(*[a.ctypes.data for a in self._in])
        self._res_ptrs = (ctypes.c_void_p * max(sz_res, 1))(*[r.ctypes.data for r in self._res])
        self._iw = (cint * max(sz_iw, 1))()
        self._w = (_DBL * max(sz_w, 1))()

        nrow, ncol, pat = self.sparsity_out[0]
        self.shape_out = (nrow,) if ncol == 1 else (nrow, ncol)
        self._scatter = None  # flat (row-major) indices of the nonzeros in a shape_out array
        if pat is not None:
            colind, row = pat
            col = np.repeat(np.arange(ncol), np.diff(colind))
            self._scatter = np.ravel_multi_index((row, col), (nrow, ncol))
        self._out0 = self._res[0]
        self._vector = pat is None and ncol == 1

        incref = _optional(lib, name + "_incref")
        decref = _optional(lib, name + "_decref")
        checkout = _optional(lib, name + "_checkout")
        release = _optional(lib, name + "_release")
        for g in (incref, decref):
            if g is not None:
                g.restype, g.argtypes = None, []
        if incref is not None:
            incref()
        mem = 0
        if checkout is not None:
            checkout.restype, checkout.argtypes = ctypes.c_int, []
            mem = checkout()
            if mem < 0:
                if decref is not None:
                    decref()
                raise RuntimeError(f"{name}_checkout failed ({mem})")
            if release is not None:
                release.restype, release.argtypes = None, [ctypes.c_int]
        self.mem = mem
        self._finalizer = weakref.finalize(
            self, self._free, lib, release if checkout is not None else None, decref, mem
        )

        fn.restype = ctypes.c_int
        fn.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        self._fn = fn
        self._call_args = (
            *(ctypes.c_void_p(ctypes.addressof(b)) for b in (self._arg_ptrs, self._res_ptrs)),
            *(ctypes.c_void_p(ctypes.addressof(b)) for b in (self._iw, self._w)),
            ctypes.c_int(mem),
        )

    # -- binding helpers -----------------------------------------------------------------------

    def _count(self, lib, suffix: str, sparsity, cint) -> int:
        n_fn = _optional(lib, self.name + suffix)
        if n_fn is not None:
            n_fn.restype, n_fn.argtypes = cint, []
            return int(n_fn())
        n = 0  # no n_in/n_out: sparsity_* returns NULL past the last one
        while sparsity(n):
            n += 1
        return n

    def _sparsity(self, sparsity, i: int):
        """(nrow, ncol, None) if dense, else (nrow, ncol, (colind, row))."""
        p = sparsity(i)
        if not p:
            raise ValueError(f"{self.name}: no sparsity pattern for index {i}")
        nrow, ncol = int(p[0]), int(p[1])
        if int(p[2]) == 1:  # compact form of a dense pattern
            return nrow, ncol, None
        colind = np.array([p[2 + j] for j in range(ncol + 1)], dtype=np.intp)
        nnz = int(colind[-1])
        row = np.array([p[3 + ncol + k] for k in range(nnz)], dtype=np.intp)
        if nnz == nrow * ncol:  # stored with explicit indices but every entry present
            return nrow, ncol, None
        return nrow, ncol, (colind, row)

    @staticmethod
    def _free(lib, release, decref, mem) -> None:  # keeps lib alive until the end
        if release is not None:
            release(mem)
        if decref is not None:
            decref()

    def close(self) -> None:
        """Release the memory slot and reference now (also done when the object is collected)."""
        self._finalizer()

    # -- the call ----------------------------------------------------------------------------

    def __call__(self, *inputs, out: np.ndarray | None = None) -> np.ndarray:
        if len(inputs) != self.n_in:
            raise TypeError(f"{self.name} takes {self.n_in} inputs, got {len(inputs)}")
        if not self._finalizer.alive:
            raise RuntimeError(f"{self.name}: called after close()")
        for buf, value in zip(self._in, inputs):  # noqa: B905 (lengths checked above)
            if type(value) is float and buf.size == 1:  # the common scalar, fast
                buf[0] = value
                continue
            a = np.asarray(value, dtype=float)
            if a.size != buf.size:
                raise ValueError(f"{self.name}: an input of {buf.size} elements was given {a.size}")
            buf[:] = a.ravel(order="F") if a.ndim > 1 else a
        rc = self._fn(*self._call_args)
        if rc != 0:
            raise RuntimeError(f"{self.name} returned {rc}")
        res = self._out0
        if out is None:
            if self._vector:
                return res.copy()
            out = np.empty(self.shape_out)
        elif out.shape != self.shape_out or out.dtype != np.float64:
            raise ValueError(
                f"{self.name}: out= is {out.dtype} {out.shape}, expected float64 {self.shape_out}"
            )
        if self._scatter is None:
            out[...] = res.reshape(self.shape_out[::-1]).T  # column-major nonzeros
        else:
            out[...] = 0.0
            out.flat[self._scatter] = res
        return out

    def __repr__(self) -> str:
        return f"CFunction({self.name!r}, {self.so_path})"


def library_path(model, key) -> Path | None:
    """The compiled library that holds ``key`` of ``model`` (None unless the backend is
    compiled); an unknown ``key`` is a KeyError."""
    entry = model.manifest.forms[model.form].functions[key]
    return model.libraries.get(entry.library)


def compiled_function(model, key) -> CFunction | None:
    """The generated function ``key`` of ``model`` as a :class:`CFunction`, or None when the model
    is not compiled (``model.backend != "compiled"``) or its library cannot be loaded.

    An unknown ``key`` is a KeyError (as ``model[key]`` would be).
    """
    entry = model.manifest.forms[model.form].functions[key]
    so = library_path(model, key)
    if so is None or not Path(so).is_file():
        return None
    try:
        return CFunction(so, entry.name)
    except (OSError, AttributeError):  # not loadable, or not the library it should be
        return None
