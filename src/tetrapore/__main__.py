import sys

from tetrapore.cli import main

sys.exit(main())
