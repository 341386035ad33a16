"""Reading a case file's bytes (trackcalc.iotools.load): what editors and fuzzers put there.

A UTF-8 byte order mark, old-Mac (CR) and Windows (CRLF) line ends are read as the file
means them; numbers beyond what a float (or Python's conversion of digits) holds are one
line naming the key.  Cases read from the same text are compared exactly: the same text
gives the same floats.
"""

from __future__ import annotations

import pytest

import trackcalc
from trackcalc import CaseFileError, load_case
from trackcalc.iotools.load import case_text_of

TEXT = trackcalc.default_case_text()


def line_of(start: str) -> int:
    """The number of the default case file's line that starts with ``start``."""
    return next(i for i, ln in enumerate(TEXT.splitlines(), start=1) if ln.startswith(start))


K_LINE = line_of('K = "25 mm"')


def write(tmp_path, data: bytes, name="case.toml"):
    p = tmp_path / name
    p.write_bytes(data)
    return p


@pytest.mark.parametrize("data", [
    b"\xef\xbb\xbf" + TEXT.encode(),                       # Notepad's UTF-8 with a BOM
    TEXT.replace("\n", "\r").encode(),                      # old Mac: CR alone
    TEXT.replace("\n", "\r\n").encode(),                    # Windows
    b"\xef\xbb\xbf" + TEXT.replace("\n", "\r\n").encode(),  # both
], ids=["bom", "cr", "crlf", "bom-crlf"])
def test_a_bom_and_any_line_ends_read_as_the_plain_file(tmp_path, data):
    # issue 17: "malformed TOML: Invalid statement (at line 1, column 1)" for the BOM,
    # "Found invalid character '\r'" for CR line ends
    case = load_case(write(tmp_path, data))
    want = trackcalc.default_case()
    assert (case.soil, case.vehicle, case.track, case.run) == (
        want.soil, want.vehicle, want.track, want.run)


def test_line_numbers_of_a_cr_file_are_its_lines(tmp_path):
    bad = TEXT.replace('c_a = "2.69 kPa"', "c_a = = 3").replace("\n", "\r")
    with pytest.raises(CaseFileError, match=rf"malformed TOML: .*line {line_of('c_a =')},"):
        load_case(write(tmp_path, bad.encode()))


def test_case_text_of_changes_only_what_toml_refuses():
    assert case_text_of(b'a = "x"\r\nb = 1\n') == 'a = "x"\nb = 1\n'
    assert case_text_of(b"\xef\xbb\xbfa = 1") == "a = 1"
    assert case_text_of("a = '\ufeff'".encode()) == "a = '\ufeff'"  # only a leading BOM
    with pytest.raises(CaseFileError, match="not UTF-8 text"):
        case_text_of(b"\xff\xfe", "x.toml: ")


@pytest.mark.parametrize("line, words", [
    # issue 17: tomllib's ValueError "Exceeds the limit (4300 digits)", a traceback
    ("K = { value = \"25 mm\", sd = 1" + "0" * 4999 + " }",
     f"line {K_LINE}: [soil] K sd = 10000000... (5000 digits) is too large"),
    ("K = 1" + "0" * 4999, f"line {K_LINE}: [soil] K = 10000000... (5000 digits) is too large"),
    # issue 17: OverflowError "int too large to convert to float", a traceback
    ("K = { value = \"25 mm\", sd = 1" + "0" * 399 + " }",
     "[soil] K sd = 10000000... (400 digits) is too large"),
])
def test_a_number_too_large_for_any_float_is_one_line_naming_the_key(tmp_path, line, words):
    p = write(tmp_path, TEXT.replace('K = "25 mm"', line).encode())
    with pytest.raises(CaseFileError) as info:
        load_case(p)
    msg = str(info.value)
    assert msg.startswith(f"{p}: ") and words in msg
    assert "\n" not in msg and len(msg) < 300


@pytest.mark.parametrize("sd", ['"1e400"', '"1e400 mm"', "1e400", '"1' + "0" * 90 + 'e300 mm"'])
def test_a_huge_float_sd_is_refused_by_name(tmp_path, sd):
    p = write(tmp_path, TEXT.replace('K = "25 mm"', f'K = {{ value = "25 mm", sd = {sd} }}')
              .encode())
    with pytest.raises(CaseFileError, match=r"\[soil\] K sd = .* is not finite"):
        load_case(p)
