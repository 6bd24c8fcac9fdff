"""``python -m baja_control.deploy`` = ``baja-deploy``."""

import sys

from baja_control.deploy.cli import main

sys.exit(main())
