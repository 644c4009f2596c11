"""Docs that cannot drift: every repository path the README and `docs/` name (in backticks or as a
relative link) exists, and no source comment cites an issue of a tracker outside the repository."""

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
# Written by the commands (not in a clone): named in the docs as what a command produces.
GENERATED = ("dist/", "validation/out/", "models/", "target/", ".venv/")
PLACEHOLDER = re.compile(r"[<>*{}…$]|\.\.\.")


def _named_paths(text: str) -> set[str]:
    """Backticked tokens that start at a top-level entry of the repository, and relative
    markdown links."""
    tops = {p.name for p in ROOT.iterdir()}
    found = set()
    for token in re.findall(r"`([^`\s]+)`", text):
        token = token.split(":")[0].rstrip(".,;")
        first = token.split("/")[0]
        if "/" in token and first in tops:
            found.add(token)
    for link in re.findall(r"\]\(([^)#\s]+)(?:#[^)\s]*)?\)", text):
        if not re.match(r"[a-z]+:", link):
            found.add(link)
    return found


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_every_path_a_doc_names_exists(doc):
    text = doc.read_text(encoding="utf-8")
    missing = []
    for path in sorted(_named_paths(text)):
        if path.startswith(GENERATED) or PLACEHOLDER.search(path):
            continue
        here = (doc.parent / path) if not (ROOT / path).exists() else ROOT / path
        if not here.exists():
            missing.append(path)
    assert not missing, f"{doc.relative_to(ROOT)} names missing files: {missing}"


def test_the_path_check_sees_a_missing_file(tmp_path):
    assert "tests/rust/no_such_test.rs" in _named_paths(
        "see `tests/rust/no_such_test.rs`."
    )
    assert not (ROOT / "tests/rust/no_such_test.rs").exists()


def test_no_comment_cites_an_outside_tracker():
    files = subprocess.run(
        ["git", "ls-files", "*.rs", "*.py", "*.sh", "*.toml"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    cited = []
    pattern = re.compile(r"(#|//).*\b[Ii]ssue\s*#?\d+")
    for f in files:
        for k, line in enumerate((ROOT / f).read_text(encoding="utf-8").splitlines()):
            if pattern.search(line):
                cited.append(f"{f}:{k + 1}: {line.strip()}")
    assert not cited, cited
