import sys

from .cli.cosim import main

sys.exit(main())
