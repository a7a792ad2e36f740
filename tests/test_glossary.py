"""The glossary defines every term the README and the docs use, and each page links it
before its first use of one (docs/explanation/glossary.md)."""

import re

import pytest
from conftest import ROOT

GLOSSARY = ROOT / "docs" / "explanation" / "glossary.md"
# term (as the glossary's bold entry begins) -> how the pages write it
TERMS = {
    "OSC": r"\bOSC\b",
    "LIF": r"\bLIF\b",
    "PES": r"\bPES\b",
    "NEF": r"\bNEF\b",
    "Reading.": r"\breadings?\b",
    "`spec` reading.": r"`spec`|\bspec reading\b",
    "`best_fit` reading.": r"\bbest_fit\b",
    "Input map": r"\bsct\b|\btfww\b",
    "Input scaling": r"\bjoint_range\b|\bcalibrate\b",
    "Fit set.": r"\bfit set\b",
    "Hold-out.": r"\bhold-out\b",
    "Claims study.": r"\bclaims study\b",
    "Quick and paper scale": r"\bquick scale\b|\bpaper(?:'s)? scale\b",
    "`seeds disagree`.": r"\bseeds disagree\b",
    "`direction only`.": r"\bdirection only\b",
    "On one seed.": r"\bon one seed\b",
    "Prediction interval.": r"\bprediction interval\b",
    "Matched speed-up.": r"\bmatched speed-up\b",
    "s2 targets / s2 network.": r"\bs2 targets\b",
}
LINK = re.compile(r"\]\((?:[./]*)(?:docs/)?(?:explanation/)?glossary\.md[^)]*\)")
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def early_terms(text: str) -> list[str]:
    """The terms a page uses before its first link to the glossary (its title aside)."""
    text = re.sub(r"\A# .*\n", "", text)
    link = LINK.search(text)
    end = link.start() if link else len(text)
    return [term for term, pattern in TERMS.items() if re.search(pattern, text[:end])]


def test_the_glossary_defines_every_term():
    entries = re.findall(r"^\*\*(.+?)\*\*", GLOSSARY.read_text(), flags=re.M)
    missing = [t for t in TERMS if not any(e.startswith(t.rstrip(".")) for e in entries)]
    assert missing == []


@pytest.mark.parametrize(
    ("text", "early"),
    [
        ("A PES rule. See the [glossary](docs/explanation/glossary.md).", ["PES"]),
        ("See the [glossary](../explanation/glossary.md): PES, OSC, a reading.", []),
        ("No link, no term.", []),
        ("No link but the hold-out.", ["Hold-out."]),
        ("# The readings\n\nThe [glossary](glossary.md): a reading.", []),  # the title aside
    ],
)
def test_early_terms_by_hand(text, early):
    assert early_terms(text) == early


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_a_page_links_the_glossary_before_its_terms(page):
    if page == GLOSSARY:
        return
    assert early_terms(page.read_text()) == [], "link the glossary before these terms"
