"""`python -m pigeonlcm.cli ...`: the pigeon-swarm command without its console script."""

import sys

from pigeonlcm.cli import main

sys.exit(main())
