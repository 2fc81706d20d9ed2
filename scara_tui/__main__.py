import sys

from scara_tui.cli.main import main

sys.exit(main())
