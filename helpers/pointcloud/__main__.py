"""``python -m helpers.pointcloud --out DIR``: simulate the bundled scans and write their files (see
:func:`helpers.pointcloud.files.main`)."""

import sys

from helpers.pointcloud.files import main

sys.exit(main())
