"""``python -m validation``: regenerate docs/validation.md and its images (see ``cli``)."""

import sys

from .cli import main

sys.exit(main())
