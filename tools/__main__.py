"""`python -m tools ...` == `formation ...`."""

import sys

from .cli import main

sys.exit(main())
