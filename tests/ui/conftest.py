"""Fixtures of the ui tests: matplotlib's Agg backend, and closing what a test drew.

The backend is chosen here, once, before any test module of this folder imports pyplot
(tests/conftest.py sets ``MPLBACKEND=Agg`` only where the variable is not set already).
"""

import matplotlib
import matplotlib.pyplot as plt
import pytest

matplotlib.use("Agg")  # no display: the explorers and the app show their figures as images


@pytest.fixture
def close_figures():
    """Close every pyplot figure after the test (``pytestmark`` of the modules that draw)."""
    yield
    plt.close("all")
