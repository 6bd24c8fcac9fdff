"""``python -m baja_control.deploy`` = ``baja-deploy``."""

import sys

from baja_control.deploy.cli import main

if __name__ == "__main__":  # importing the module (e.g. a walk of the package) runs nothing
    sys.exit(main())
