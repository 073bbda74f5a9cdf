"""``python -m assemblyplan.cli``: the command line."""

import sys

from assemblyplan.cli import main

sys.exit(main())
