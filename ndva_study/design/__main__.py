"""``python -m ndva_study.design``: see :mod:`ndva_study.design.cli`."""

from .cli import main

raise SystemExit(main())
