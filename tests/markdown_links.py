"""The repository's Markdown pages link only to what exists: every relative link of every
tracked *.md file names a file or folder of the repository, and a link with a #fragment names a
heading of the page it points to (GitHub's anchors: lower case, punctuation dropped, spaces as
hyphens). The README must link to every reference page. Exit 0 when all hold, 1 otherwise.

Usage: markdown_links.py SOURCE_DIR"""
import os
import re
import subprocess
import sys

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
REFERENCE_PAGES = ["lib/README.md", "data/cases/README.md", "studies/README.md",
                   "lib/python/README.md", "tests/README.md", "studies/FINDINGS.md"]


def anchors(path):
    """GitHub's anchors of the headings of a Markdown file (outside code fences)."""
    result, fenced = set(), False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and line.startswith("#"):
            title = line.lstrip("#").strip().lower()
            title = re.sub(r"[^\w\- ]", "", title)
            result.add(title.replace(" ", "-"))
    return result


def links(path):
    """The relative links of a Markdown file, outside code fences and inline code."""
    fenced = False
    for number, line in enumerate(open(path, encoding="utf-8"), 1):
        if line.startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            continue
        for match in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
            target = match.group(1)
            if not re.match(r"^[a-z]+:", target):
                yield number, target


def main(source_dir):
    pages = subprocess.check_output(["git", "ls-files", "*.md"], cwd=source_dir, text=True).split()
    if not pages:  # not a git checkout: every Markdown file under the tree
        pages = [os.path.relpath(os.path.join(d, f), source_dir)
                 for d, _, files in os.walk(source_dir) for f in files if f.endswith(".md")]
    errors = []
    for page in pages:
        for number, target in links(os.path.join(source_dir, page)):
            path, _, fragment = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
            full = os.path.join(source_dir, resolved)
            if not os.path.exists(full):
                errors.append(f"{page}:{number}: link to {target}: {resolved} does not exist")
            elif fragment and resolved.endswith(".md") and fragment not in anchors(full):
                errors.append(f"{page}:{number}: link to {target}: no heading #{fragment}")
    readme_targets = {os.path.normpath(t.partition("#")[0])
                      for _, t in links(os.path.join(source_dir, "README.md"))}
    for page in REFERENCE_PAGES:
        if page not in readme_targets:
            errors.append(f"README.md: no link to the reference page {page}")
    for error in errors:
        print(error)
    print(f"{len(pages)} pages checked, {len(errors)} broken links")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
