"""``python -m agent.cli`` is the same as ``freeway``."""

import sys

from agent.cli import main

sys.exit(main())
