import sys

from upexdyn_mj.cli import main

sys.exit(main())
