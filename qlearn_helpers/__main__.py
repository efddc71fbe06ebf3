"""`python -m qlearn_helpers train ...`"""

import sys

from .cli import main

sys.exit(main())
