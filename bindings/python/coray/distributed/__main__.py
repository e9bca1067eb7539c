"""python -m coray.distributed: the coray-dask command (coray.distributed.cli)."""
import sys

from coray.distributed.cli import main

if __name__ == "__main__":  # not when a spawned worker process imports this module again
    sys.exit(main())
