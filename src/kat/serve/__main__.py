"""``python -m kat.serve``: the job server (what the Snakefile's ``onstart:`` starts)."""

import sys

from kat.serve.cli import main

sys.exit(main())
