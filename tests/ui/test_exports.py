"""Tests of trackcalc.ui.exports: free names, links, "Writing…" first, the notebooks' Export button.

Without a kernel a button's ``click()`` runs its handler at once (TOOLING-NOTES), so what
the button does is tested here; what the browser sees of "Writing…" is tested on the app
in tests/ui/test_app_browser.py.
"""

from __future__ import annotations

import base64
import re

import ipywidgets as widgets
import pytest

from trackcalc.core.errors import CaseFileError, InputError
from trackcalc.ui import exports
from trackcalc.ui.exports import WRITING, Busy, ExportButton, download_link, free_path, write_beside


def test_free_path_adds_a_number_before_the_suffix(tmp_path):
    assert free_path(tmp_path / "a.toml") == tmp_path / "a.toml"
    (tmp_path / "a.toml").write_text("")
    (tmp_path / "a_2.toml").write_text("")
    assert free_path(tmp_path / "a.toml") == tmp_path / "a_3.toml"


def test_write_beside_writes_in_the_working_folder_never_over_a_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    first = write_beside("05_keys.toml", "[soil]\nK = 0.04\n")
    second = write_beside("05_keys.toml", b"[soil]\nK = 0.05\n")
    assert first == tmp_path / "05_keys.toml" and second == tmp_path / "05_keys_2.toml"
    assert first.is_absolute()
    assert first.read_text(encoding="utf-8") == "[soil]\nK = 0.04\n"  # untouched by the second
    assert second.read_bytes() == b"[soil]\nK = 0.05\n"
    written = []
    third = write_beside("05_book.xlsx", lambda path: written.append(path) or path.write_bytes(
        b"PK"))
    assert written == [tmp_path / "05_book.xlsx"] and third.read_bytes() == b"PK"


def test_write_beside_goes_through_the_atomic_writer(tmp_path, monkeypatch):
    calls = []
    real = exports.write_atomic
    monkeypatch.setattr(exports, "write_atomic", lambda p, w: calls.append(p) or real(p, w))
    write_beside("a.csv", "x\n", tmp_path)
    assert calls == [tmp_path / "a.csv"]


@pytest.mark.parametrize("name", ["", "no_suffix", "sub/a.csv", "../a.csv"])
def test_write_beside_wants_a_file_name_with_its_suffix(tmp_path, name):
    with pytest.raises(InputError, match="give a file name with its suffix"):
        write_beside(name, "x", tmp_path)


def test_download_link_holds_the_files_bytes(tmp_path):
    path = write_beside("06_bands.csv", "slip,R_mean\n0.1,1.5\n", tmp_path)
    link = download_link(path)
    m = re.search(r'download="06_bands.csv" href="data:text/csv;base64,([A-Za-z0-9+/=]+)"', link)
    assert m and base64.b64decode(m.group(1)) == path.read_bytes()


def test_busy_shows_writing_and_disables_the_buttons_until_done():
    a, b = widgets.Button(), widgets.Button(disabled=True)
    shown, during = [], []
    busy = Busy([a, b], shown.append)

    def work():
        during.append((a.disabled, b.disabled, busy.running))
        assert busy.run(lambda: "again") is None  # a second click while it writes: nothing
        return 42

    assert busy.run(work) == 42
    assert shown == [WRITING] and during == [(True, True, True)]
    assert (a.disabled, b.disabled, busy.running) == (False, True, False)  # as they were
    with pytest.raises(ZeroDivisionError):
        busy.run(lambda: 1 / 0)
    assert not a.disabled and not busy.running  # set back after a failure too


def test_export_button_writes_every_file_with_its_path_and_link(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    seen = {}

    def workbook(path):
        seen["status"], seen["disabled"] = ex.status.value, ex.button.disabled
        path.write_bytes(b"PK\x03\x04")

    ex = ExportButton({"05_calibrated_keys.toml": "[soil]\n", "05_field_tests.xlsx": workbook},
                      description="Export the calibration")
    assert ex.button.description == "Export the calibration"
    ex.button.click()
    assert seen == {"status": WRITING, "disabled": True}  # "Writing…" before the work
    assert not ex.button.disabled
    assert ex.written == [tmp_path / "05_calibrated_keys.toml", tmp_path / "05_field_tests.xlsx"]
    for path in ex.written:
        assert str(path) in ex.status.value and f'download="{path.name}"' in ex.status.value
    assert "✓ Wrote 2 files" in ex.status.value
    ex.button.click()  # never over a file
    assert [p.name for p in ex.written] == ["05_calibrated_keys_2.toml", "05_field_tests_2.xlsx"]


def test_export_button_writes_all_or_none(tmp_path):
    def refused(path):
        raise CaseFileError(f"{path} is open in LibreOffice")

    ex = ExportButton({"a.csv": "x\n", "b.xlsx": refused, "c.csv": "y\n"}, folder=tmp_path)
    assert ex.export() is None
    assert "Export failed" in ex.status.value and "open in LibreOffice" in ex.status.value
    assert "Nothing was written" in ex.status.value
    assert list(tmp_path.iterdir()) == [] and ex.written == []


def test_export_button_shows_an_unexpected_error_rather_than_losing_it(tmp_path):
    ex = ExportButton({"a.csv": lambda path: 1 / 0}, folder=tmp_path)
    ex.button.click()
    assert "unexpected ZeroDivisionError" in ex.status.value and not ex.button.disabled


def test_export_button_without_a_kernel_says_what_it_does():
    ex = ExportButton({"06_uncertainty.xlsx": b"", "06_bands.csv": ""})
    bundle = ex._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"] == ("ExportButton: Run the notebook to get the button "
                                    "“Export”: it writes 06_uncertainty.xlsx, 06_bands.csv "
                                    "beside this notebook.")
    assert "VBox" not in bundle["text/plain"]


def test_export_button_needs_files():
    with pytest.raises(InputError, match="at least one file"):
        ExportButton({})
