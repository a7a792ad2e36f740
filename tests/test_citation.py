"""CITATION.cff against the Citation File Format 1.2.0's rules (the ones cffconvert
--validate checks that this file can break), and against the project it cites.

cffconvert is not in the lock (it would pin older versions of packages the project
uses), so these are the format's rules written out: the required keys, the shape of an
author and of a reference, and the version and licence the project itself declares."""

import re
import tomllib
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
CFF = yaml.safe_load((ROOT / "CITATION.cff").read_text())
REQUIRED = ("cff-version", "message", "title", "authors")  # CFF 1.2.0's required keys
PERSON_KEYS = ("family-names", "given-names", "name-particle", "name-suffix", "alias")
TYPES = ("software", "dataset")  # the values the format allows for the top-level type


def _is_author(author: object) -> bool:
    """A person (at least one of its name keys) or an entity (``name``), as CFF 1.2.0."""
    if not isinstance(author, dict):
        return False
    return isinstance(author.get("name"), str) or any(
        isinstance(author.get(key), str) for key in PERSON_KEYS
    )


def test_the_required_keys_and_their_types():
    for key in REQUIRED:
        assert key in CFF, f"CITATION.cff lacks the required key {key!r}"
    assert CFF["cff-version"] == "1.2.0"
    assert isinstance(CFF["message"], str) and isinstance(CFF["title"], str)
    assert CFF.get("type", "software") in TYPES
    assert CFF["authors"] and all(_is_author(a) for a in CFF["authors"])


def test_every_reference_has_a_type_a_title_and_authors():
    assert CFF["references"], "the paper it reproduces is its reference"
    for reference in CFF["references"]:
        assert isinstance(reference.get("type"), str) and isinstance(reference.get("title"), str)
        assert reference["authors"] and all(_is_author(a) for a in reference["authors"])
        assert isinstance(reference.get("year", 0), int)


def test_the_version_and_licence_are_the_projects():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert str(CFF["version"]) == project["version"]
    assert (ROOT / "LICENSE").read_text().startswith(f"{CFF['license']} License")


@pytest.mark.parametrize("author", [{"affiliation": "x"}, "Supic", {"name": 3}])
def test_an_author_without_a_name_is_refused(author):
    assert not _is_author(author)


def test_the_readme_bibtex_cites_the_same_paper():
    paper = CFF["references"][0]
    readme = (ROOT / "README.md").read_text()
    bibtex = readme[readme.index("@inproceedings") :]
    title = re.search(r"title\s*=\s*\{(.*?)\},", bibtex, re.S).group(1)
    assert " ".join(title.split()) == paper["title"]
    assert f"year      = {{{paper['year']}}}" in bibtex
    for author in paper["authors"]:
        assert f"{author['family-names']}, {author['given-names']}" in bibtex


def test_the_newest_release_is_the_changelogs_and_the_citations():
    """CHANGELOG.md's first release heading, `## <version> (<date>)`, names the version
    and date CITATION.cff and pyproject.toml give."""
    import datetime
    import re

    changelog = (ROOT / "CHANGELOG.md").read_text()
    version, date = re.search(r"^## (\d+\.\d+\.\d+) \((\d{4}-\d{2}-\d{2})\)$", changelog,
                              flags=re.M).groups()  # fmt: skip
    assert version == str(CFF["version"])
    released = CFF["date-released"]
    assert date == (released.isoformat() if isinstance(released, datetime.date) else released)
