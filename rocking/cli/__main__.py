"""``python -m rocking.cli``: the ``rocking`` command."""

import sys

from .main import main

sys.exit(main())
