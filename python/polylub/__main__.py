"""``python -m polylub`` is the ``polylub`` command."""

import sys

from .cli import main

sys.exit(main())
