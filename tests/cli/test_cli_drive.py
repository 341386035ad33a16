"""`trackcalc run` and the drive (issue 18): the lines under the table, bad values in one line."""

import pytest

import trackcalc
from trackcalc.models.drive import drive_onsets, drive_text


def test_run_says_the_pretension_the_drive_needs(run_main):
    code, out, err = run_main("run", "--model", "uniform", "--slip", "0:0.6:13")
    assert code == 0, err
    lines = out.splitlines()
    at = lines.index("drive: constant tensioner; pretension 2.5 kN per track")
    case = trackcalc.default_case()
    expected = drive_text(case, drive_onsets(trackcalc.sweep(case, "uniform",
                                                             [i / 20 for i in range(13)]), case))
    assert lines[at:at + len(expected)] == expected
    assert len(expected) == 2  # the default case's drive never limits: no onset line
    assert not any("slips on its drive wheel" in ln for ln in lines)


def test_run_of_a_locked_case_says_where_the_drive_limits(case_file, run_main):
    path = case_file([('wrap_angle = "180 deg"', 'wrap_angle = "180 deg"\ntensioner = "locked"')])
    code, out, err = run_main("run", path, "--model", "uniform,flexible")
    assert code == 0, err
    assert ("drive: locked tensioner, a = 0.5 (the layout's estimate: 0.26 rear drive, 0.76 "
            "front drive); pretension 2.5 kN per track") in out
    assert "drive: it never limits over these slips from a pretension of: uniform 6.31 kN" in out
    assert ("drive: the track slips on its drive wheel from slip 0.0178 (uniform), "
            "0.0236 (flexible)") in out
    assert "(drive limit)" in out  # the table still flags the rows


def test_kinetic_friction_warns_once_in_one_line(case_file, run_main):
    path = case_file([('wrap_angle = "180 deg"', 'wrap_angle = "180 deg"\ntensioner = "locked"'
                       "\ndrive_friction_kinetic = 0.4")])
    code, out, err = run_main("run", path, "--model", "uniform")
    assert code == 0, err
    warned = [ln for ln in err.splitlines() if "stick and slip" in ln]
    assert len(warned) == 1 and warned[0].startswith("trackcalc: warning: ")


@pytest.mark.parametrize("new, words", [
    ('tensioner = "spring"', ["[track] tensioner = 'spring'", "constant, locked"]),
    ("tight_share = 1.2", ["[track] tight_share = 1.2", "(0, 1)"]),
    ("tight_share = 0", ["[track] tight_share = 0", "(0, 1)"]),
    ("drive_friction_kinetic = 0.7",
     ["[track] drive_friction_kinetic = 0.7", "drive_friction = 0.5"]),
])
def test_bad_drive_values_are_one_line(case_file, run_main, new, words):
    path = case_file([('wrap_angle = "180 deg"', f'wrap_angle = "180 deg"\n{new}')])
    code, out, err = run_main("run", path)
    assert code == 2
    line = err.strip()
    assert "\n" not in line and line.startswith("trackcalc: error: "), err
    for w in words:
        assert w in line, line
