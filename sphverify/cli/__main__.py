"""``python -m sphverify.cli``: the ``sphverify`` command."""
import sys

from . import main

sys.exit(main())
