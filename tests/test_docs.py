"""The pages are the repository's own: every relative link in README.md and docs/ leads to a
file of the repository (and an anchor to a heading of it), and no page points outside the
repository or at an issue number."""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
LINK = re.compile(r"\]\(([^)\s]+)\)")
OUTSIDE = re.compile(r"\.\./shared|/work/|targets\.md|methods\.md|\bissues? #?\d+|(?<![\w&])#\d+\b")


def anchors(page):
    """GitHub's anchors of a page's headings."""
    out = set()
    for line in page.read_text().splitlines():
        if line.startswith("#"):
            title = line.lstrip("#").strip().lower()
            out.add(re.sub(r"[^\w\- ]", "", title).replace(" ", "-"))
    return out


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_links_lead_inside_the_repository(page):
    for target in LINK.findall(page.read_text()):
        if re.match(r"[a-z]+:", target):
            continue                                    # a web address
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        assert dest.is_file() and ROOT in dest.parents, (page.name, target)
        if anchor and dest.suffix == ".md":
            assert anchor in anchors(dest), (page.name, target)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_page_points_outside_the_repository_or_at_an_issue(page):
    found = [m.group(0) for m in OUTSIDE.finditer(page.read_text())]
    assert not found, (page.name, found)
