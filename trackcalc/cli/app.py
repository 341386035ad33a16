"""``trackcalc app``: the dashboard in the browser, served by Voilà (the app extra).

The work is :func:`trackcalc.ui.appserver.main`'s: it checks the case and the
options, starts the server and says what to install when the app extra
(Voilà, ipywidgets, matplotlib, ipympl) is missing.
"""

from __future__ import annotations

from ..iotools.atomic import OutputTransaction
from ..ui.appserver import main as app_main

__all__ = ["cmd_app"]


def cmd_app(args, outputs: OutputTransaction) -> int:  # writes no file: outputs stays empty
    """``trackcalc app``: serve the dashboard until Ctrl-C."""
    return app_main(args.case, port=args.port, open_browser=not args.no_browser,
                    idle_timeout=args.idle_timeout, max_pages=args.max_pages)
