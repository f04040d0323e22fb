"""`python -m vehicle_sim ...` == `formation vehicle ...`."""

import sys

from .cli import main

sys.exit(main())
