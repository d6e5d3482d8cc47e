import sys

from adverbs.cli import main

sys.exit(main())
