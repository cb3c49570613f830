"""``python -m ltlcomm.cli``: the same as the ``ltlcomm`` command."""

import sys

from ltlcomm.cli import main

sys.exit(main())
