"""The source describes the code as it is: issue numbers and commit hashes belong in git
and CHANGELOG.md, not in src/."""

import re

import pytest
from conftest import ROOT

# an issue number: "issue 14", "#41" (up to four digits: "#999999" is a colour)
ISSUE = re.compile(r"\bissues? #?\d+\b|(?<![\w&])#\d{1,4}\b", re.I)
# a word of 7-40 hex digits with at least one digit and one letter, not a 0x literal
HASH = re.compile(r"(?<![\w.])(?=[0-9a-f]*\d)(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}\b")
SOURCES = sorted((ROOT / "src" / "neuroarm").rglob("*.py"))


def history_in(text: str) -> list[str]:
    return [m[0] for m in ISSUE.finditer(text)] + [m[0] for m in HASH.finditer(text)]


@pytest.mark.parametrize(
    ("text", "found"),
    [
        ("The controller comparison (issue 14): PD only", ["issue 14"]),
        ("as committed in 70c7354, and after", ["70c7354"]),
        ("see #41 for the lock", ["#41"]),
        ("a mask 0xdeadbeef1 and 1.5e-05 and a run digest d0270b0e", ["d0270b0e"]),
        ("shape (3, 11), dt 0.001, 1234567 steps, tissues 12", []),
        ('the colours "#999999" and "#009E73"', []),
    ],
)
def test_history_is_found_by_hand(text, found):
    assert history_in(text) == found


def test_no_issue_number_or_commit_hash_in_the_source():
    found = {
        str(path.relative_to(ROOT)): hits
        for path in SOURCES
        if (hits := history_in(path.read_text()))
    }
    assert not found, f"issue numbers or commit hashes in src/ (git holds them): {found}"
