#!/usr/bin/env python3
"""``python validation/validate.py`` (``make validate``): a thin entry point to ``validation.cli``.

Run as a script, Python puts this folder first on the path; the repository root goes there
instead so that ``validation`` is imported as the package.
"""

import sys
from pathlib import Path

if __name__ == "__main__":
    sys.path[0] = str(Path(__file__).resolve().parents[1])

from validation.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
