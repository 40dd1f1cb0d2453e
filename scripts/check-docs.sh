#!/usr/bin/env bash
# Checks the documentation: README.md is at most 250 lines; every relative
# Markdown link (and image) in README.md, CONTRIBUTING.md (when present) and
# docs/**/*.md points at a file or folder that exists, and at a heading or
# HTML anchor that exists when it names one (#anchor, GitHub's heading ids);
# every page under docs/ is listed in docs/SUMMARY.md. Prints every problem
# and exits 1 when there is one. Needs bash and python3 (standard library).
#
#   bash scripts/check-docs.sh
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 - "$@" <<'PY'
import os
import re
import sys
from urllib.parse import unquote

MAX_README_LINES = 250
problems = []


def markdown_files():
    files = ["README.md"]
    if os.path.isfile("CONTRIBUTING.md"):
        files.append("CONTRIBUTING.md")
    for folder, dirs, names in os.walk("docs"):
        dirs.sort()
        files += sorted(os.path.join(folder, n) for n in names if n.endswith(".md"))
    return files


def prose_lines(text):
    """(line number, line) outside fenced code blocks, inline code removed."""
    fence = None
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.lstrip()
        marker = re.match(r"(`{3,}|~{3,})", stripped)
        if fence is None and marker:
            fence = marker.group(1)[0] * 3
            continue
        if fence is not None:
            if stripped.startswith(fence):
                fence = None
            continue
        yield number, re.sub(r"(`+).+?\1", "", line)


def slug(heading):
    """GitHub's id for a heading: lower case, punctuation dropped, spaces to -."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links keep their text
    text = text.replace("`", "").strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


anchor_cache = {}


def anchors(path):
    if path not in anchor_cache:
        found, seen = set(), {}
        with open(path, encoding="utf-8") as f:
            text = f.read()
        fence = None
        for line in text.splitlines():
            stripped = line.lstrip()
            marker = re.match(r"(`{3,}|~{3,})", stripped)
            if fence is None and marker:
                fence = marker.group(1)[0] * 3
                continue
            if fence is not None:
                if stripped.startswith(fence):
                    fence = None
                continue
            heading = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
            if heading:
                base = slug(heading.group(1))
                count = seen.get(base, 0)
                seen[base] = count + 1
                found.add(base if count == 0 else f"{base}-{count}")
            for name in re.findall(r"<a\s+(?:id|name)=\"([^\"]+)\"", line):
                found.add(name)
        anchor_cache[path] = found
    return anchor_cache[path]


INLINE = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*(<[^>]*>|[^)\s]+)(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*(<[^>]*>|\S+)")


def targets(text):
    for number, line in prose_lines(text):
        for match in INLINE.finditer(line):
            yield number, match.group(1)
        match = REFERENCE.match(line)
        if match:
            yield number, match.group(1)


def check_links(source):
    with open(source, encoding="utf-8") as f:
        text = f.read()
    for number, target in targets(text):
        target = target.strip("<>")
        if re.match(r"[a-zA-Z][a-zA-Z0-9+.-]*:", target):  # http:, https:, mailto:
            continue
        where = f"{source}:{number}"
        path, _, anchor = target.partition("#")
        path = unquote(path)
        if path == "":
            resolved = source
        elif path.startswith("/"):
            resolved = os.path.normpath(path.lstrip("/"))
        else:
            resolved = os.path.normpath(os.path.join(os.path.dirname(source), path))
        if not os.path.exists(resolved):
            problems.append(f"{where}: link to `{target}`: {resolved} does not exist")
            continue
        if anchor and resolved.endswith(".md") and os.path.isfile(resolved):
            if unquote(anchor) not in anchors(resolved):
                problems.append(
                    f"{where}: link to `{target}`: {resolved} has no heading or anchor `#{anchor}`"
                )


with open("README.md", encoding="utf-8") as f:
    readme_lines = len(f.read().splitlines())
if readme_lines > MAX_README_LINES:
    problems.append(
        f"README.md: {readme_lines} lines, at most {MAX_README_LINES}: move the details to docs/"
    )

files = markdown_files()
for source in files:
    check_links(source)

summary = os.path.join("docs", "SUMMARY.md")
if not os.path.isfile(summary):
    problems.append(f"{summary} is missing: it lists the pages of the book")
else:
    with open(summary, encoding="utf-8") as f:
        summary_text = f.read()
    listed = set()
    for _, target in targets(summary_text):
        path = unquote(target.strip("<>").partition("#")[0])
        if path:
            listed.add(os.path.normpath(os.path.join("docs", path)))
    for page in files:
        if page.startswith("docs" + os.sep) and page != summary and page not in listed:
            problems.append(f"{page}: not listed in {summary}; add a line `- [Title]({os.path.relpath(page, 'docs')})`")

if problems:
    print(f"check-docs: {len(problems)} problem(s):", file=sys.stderr)
    for problem in problems:
        print(f"  - {problem}", file=sys.stderr)
    sys.exit(1)
print(f"check-docs: README.md {readme_lines} lines; links of {len(files)} Markdown files resolve; every docs/ page is in SUMMARY.md")
PY
