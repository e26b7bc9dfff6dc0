"""``python -m helpers.pointcloud --out DIR``: simulate the bundled scans and write their files."""

from helpers.pointcloud.files import main

raise SystemExit(main())
