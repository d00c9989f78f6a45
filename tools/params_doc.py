"""Writes the parameter tables of docs/cli.md §2 from the registry (python/polylub/params.py).

    .venv/bin/python tools/params_doc.py          # rewrite the tables
    .venv/bin/python tools/params_doc.py --check  # exit 1 if they differ (tests/test_params.py does this)
"""

import os
import sys

from polylub.params import SECTIONS, markdown_table

DOC = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", "cli.md")


def rewrite(text):
    """docs/cli.md with the table under each '### [section]' replaced by the registry's."""
    lines = text.split("\n")
    out, i = [], 0
    while i < len(lines):
        out.append(lines[i])
        sec = lines[i][5:-1] if lines[i].startswith("### [") and lines[i].endswith("]") else None
        i += 1
        if sec not in SECTIONS:
            continue
        while i < len(lines) and not lines[i].startswith("|"):
            out.append(lines[i])
            i += 1
        while i < len(lines) and lines[i].startswith("|"):
            i += 1
        out.extend(markdown_table(sec))
    return "\n".join(out)


def main(argv):
    with open(DOC, encoding="utf-8") as f:
        text = f.read()
    new = rewrite(text)
    if "--check" in argv:
        return 0 if new == text else 1
    with open(DOC, "w", encoding="utf-8") as f:
        f.write(new)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
