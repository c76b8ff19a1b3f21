"""``python -m app`` runs the ``inbetweener`` command line."""

from app.cli import main

raise SystemExit(main())
