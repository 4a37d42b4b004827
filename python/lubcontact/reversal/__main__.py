"""python3 -m lubcontact.reversal: the driver's command line (lubcontact.reversal.cli)."""

import sys

from .cli import main

sys.exit(main())
