import sys

from adverbs.cli.main import main

sys.exit(main())
