"""What a fit's --toml fragment is, read as a case (trackcalc.iotools.soiltoml.fragment_note).

The fragments the writers make are read back here from the writers themselves
(fit_soil_toml with the header fit-sinkage writes, traction_fit_toml); the command line's
end-to-end check, ``trackcalc run fitted.toml``, is in tests/cli/test_cli.py.
"""

from __future__ import annotations

import tomllib

import pytest

import trackcalc
from trackcalc.iotools.datafiles import sample_records
from trackcalc.iotools.records import read_shear_csv, read_sinkage_csv
from trackcalc.iotools.soiltoml import case_text, fit_soil_toml, fragment_note

SINKAGE_HEADER = ("[soil] values fitted by trackcalc 0.1.0 (fit-sinkage) from plates.csv:",
                  "k_c, k_phi, n jointly over 3 plate sizes by nonlinear least squares.")


@pytest.fixture(scope="module")
def sinkage_toml():
    fit = read_sinkage_csv(sample_records("sinkage")).fit()
    return fit_soil_toml(fit, SINKAGE_HEADER)


def test_a_fit_fragment_says_which_command_wrote_it_and_how_to_use_it(sinkage_toml):
    note = fragment_note(sinkage_toml)
    assert note.startswith("the [soil] values that trackcalc fit-sinkage --toml fitted (from "
                           "plates.csv), not a whole case: paste its [soil] lines into a case "
                           "file's [soil] table")
    assert "trackcalc init case.toml" in note


def test_the_fragment_merged_into_a_case_is_a_case(sinkage_toml):
    shear = read_shear_csv(sample_records("shear-rubber")).fit()
    sinkage = read_sinkage_csv(sample_records("sinkage")).fit()
    merged = case_text(fit_soil_toml([sinkage, shear], SINKAGE_HEADER))
    assert fragment_note(merged) is None  # the header is kept, but the case is whole
    trackcalc.parse_case(tomllib.loads(merged))
    # a case with the sinkage fit's soil alone lacks c_a, delta, K: its own error says so
    assert fragment_note(case_text(sinkage_toml)) is None


def test_a_shear_fragment_without_its_header_is_still_recognised():
    fit = read_shear_csv(sample_records("shear-rubber")).fit()
    bare = fit_soil_toml(fit)  # no comment lines at all
    assert fragment_note(bare).startswith("only values with their sd ({ value, sd }), as "
                                          "trackcalc fit-sinkage, fit-shear and fit-traction "
                                          "--toml write them, not a whole case")


def test_the_traction_header_gives_the_case_toml_command():
    text = ("# Made by: trackcalc fit-traction case.toml 'my runs.csv' --free K --toml k.toml\n"
            "# soil.K calibrated by trackcalc to traction records my runs.csv:\n"
            "\n[soil]\nK = { value = 0.04, sd = 0.001 }  # m\n")
    note = fragment_note(text)
    assert ("trackcalc fit-traction case.toml 'my runs.csv' --free K --case-toml "
            "calibrated.toml") in note
    assert note.startswith("the values soil.K that trackcalc fit-traction --toml calibrated")


@pytest.mark.parametrize("text", [
    trackcalc.default_case_text(),                 # a case
    "[soil]\nK = 0.025\n",                          # a part of a case, not a fit's
    "# soil.K calibrated by trackcalc to traction records r.csv:\n"
    "# Every key of the starting case, SI, the calibrated ones commented.\n[soil]\nK = 1\n",
    "not toml at all = = =",
])
def test_other_texts_are_no_fragments(text):
    assert fragment_note(text) is None
