"""The counts the command line accepts and the memory they would take (issue 17)."""

from __future__ import annotations

import pytest

from trackcalc.cli import limits
from trackcalc.cli.limits import check_memory, check_seed, memory_budget, round_down, size_text
from trackcalc.core.errors import CaseFileError


def test_the_budget_is_half_the_machine_s_memory():
    total = limits.physical_memory()
    if total is None:  # a system that does not say: no memory check
        assert memory_budget() is None
    else:
        assert total > 2 ** 26 and memory_budget() == total // 2


def test_memory_check_refuses_beyond_the_budget_in_one_line(monkeypatch):
    monkeypatch.setattr(limits, "memory_budget", lambda: 4_000_000_000)
    check_memory("--samples 10", 4_000_000_000, "fewer")  # at the budget: accepted
    with pytest.raises(CaseFileError) as info:
        check_memory("--samples 10", 4_000_000_001, "give fewer")
    assert str(info.value) == ("--samples 10 needs about 4 GB of memory, more than half of "
                               "this machine's 8 GB: give fewer")
    monkeypatch.setattr(limits, "memory_budget", lambda: None)
    check_memory("--samples 10", 10 ** 20, "fewer")  # unknown memory: not refused


def test_seeds_are_whole_numbers_from_zero():
    check_seed(0)
    check_seed(10 ** 40)  # numpy's SeedSequence takes any size
    with pytest.raises(CaseFileError, match=r"^--seed -1 must be a whole number >= 0"):
        check_seed(-1)


def test_sizes_and_limits_for_people():
    assert [size_text(b) for b in (512, 2.5e3, 1.234e9, 9.99e9, 3.07e18 * 1.2)] == [
        "512 B", "2.5 kB", "1.2 GB", "10 GB", "3.7 EB"]
    assert [round_down(n) for n in (0, 99, 100, 718890, 1_000_000, 123_456_789)] == [
        0, 99, 100, 710000, 1_000_000, 120_000_000]


def test_the_limits_stated_in_the_help_are_the_code_s():
    from trackcalc.cli import build_parser

    sub = build_parser()._subparsers._group_actions[0].choices
    run = {a.dest: a.help for a in sub["run"]._actions}
    sensitivity = {a.dest: a.help for a in sub["sensitivity"]._actions}
    assert f"({limits.MIN_SAMPLES} to {limits.MAX_SAMPLES:,}, within half the memory)" \
        in run["samples"]
    assert f"a power of 2 up to {limits.MAX_SOBOL_SAMPLES}" in sensitivity["samples"]
    assert ">= 0" in run["seed"] and ">= 0" in sensitivity["seed"]
