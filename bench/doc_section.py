"""The benchmark scripts' sections of docs/performance.md: each script owns the text between its
begin and end markers and replaces only that."""

import os
import re


def write_doc_section(path, begin, end, text):
    """Replaces the section of path from begin to end (markers included) with text, which holds
    the markers, or appends text when path has no such section; the rest is left as it is."""
    old = open(path).read() if os.path.exists(path) else ""
    if not text.endswith("\n"):
        text += "\n"
    pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end) + "\n?", re.S)
    new = pattern.sub(lambda _: text, old) if pattern.search(old) else \
        old.rstrip("\n") + "\n\n" + text
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(new)
    os.replace(tmp, path)
