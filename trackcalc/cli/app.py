"""``trackcalc app``: the dashboard in the browser, served by Voilà (the app extra).

The work is :func:`trackcalc.ui.app.main`'s; without the app extra
(ipywidgets, matplotlib) the command says what to install.
"""

from __future__ import annotations

import sys

from ..iotools.atomic import OutputTransaction
from .console import say

try:
    from ..ui.app import main as app_main
except ModuleNotFoundError:  # ipywidgets or matplotlib: the app extra is not installed
    app_main = None

__all__ = ["cmd_app"]


def cmd_app(args, outputs: OutputTransaction) -> int:  # writes no file: outputs stays empty
    """``trackcalc app``: serve the dashboard until Ctrl-C."""
    if app_main is None:
        say("trackcalc: error: install the app extra: pip install 'trackcalc[app]'",
            file=sys.stderr)
        return 2
    return app_main(args.case, port=args.port, open_browser=not args.no_browser)
