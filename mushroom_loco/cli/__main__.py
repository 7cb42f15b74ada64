"""``python -m mushroom_loco.cli``: the same as the ``mushroom-loco`` command."""

import sys

from mushroom_loco.cli.main import main

sys.exit(main())
