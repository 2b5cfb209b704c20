"""lzeebe: symbolic-to-numeric equations of motion for the LZEEBE flexible spacecraft.

Layers (one way only):
  lzeebe.derivation  SymPy: energies -> Lagrange's equations -> CasADi functions in generated/
  lzeebe.runtime     NumPy/CasADi: runs on what generated/ holds; never imports SymPy or derivation
"""

__version__ = "0.1.0"
