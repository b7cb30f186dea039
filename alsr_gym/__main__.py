"""``python -m alsr_gym``: the same as the ``alsr-gym`` console script."""

from .cli import main

raise SystemExit(main())
