"""``python -m coursekit.slides``: build every chapter's deck (see :mod:`coursekit.slides`)."""

from coursekit.slides import main

raise SystemExit(main())
