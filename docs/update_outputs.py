"""Rewrite the printed output of every ``>>>`` example of a docs page by running it.

    .venv/bin/python docs/update_outputs.py docs/tutorial.md

Run it from an empty folder (the pages write files where they run, as the test does:
``tests/test_docs.py`` runs each page in a fresh folder). An expected output that still
matches under doctest's ELLIPSIS rule (``...`` for a path or a time) is kept as written;
everything else is replaced by what the example prints now. Read the diff before committing:
the prose beside the examples quotes some of the numbers.
"""
import contextlib
import doctest
import io
import sys

path = sys.argv[1]
text = open(path, encoding="utf-8").read()
parser = doctest.DocTestParser()
pieces = parser.parse(text)
ns: dict = {"__name__": "__doc__"}
checker = doctest.OutputChecker()
flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
out = []
for piece in pieces:
    if isinstance(piece, str):
        out.append(piece)
        continue
    ex = piece
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        try:
            code = compile(ex.source, "<doc>", "single")
            exec(code, ns)
        except Exception as e:
            print(f"Traceback (most recent call last):\n  ...\n{type(e).__name__}: {e}")
    got = buf.getvalue()
    if ex.want and checker.check_output(ex.want, got, flags):
        got = ex.want
    indent = " " * ex.indent
    src_lines = ex.source.rstrip("\n").split("\n")
    block = [indent + ">>> " + src_lines[0]] + [indent + "... " + s for s in src_lines[1:]]
    for line in got.rstrip("\n").split("\n") if got else []:
        block.append(indent + line if line.strip() else indent + "<BLANKLINE>")
    out.append("\n".join(block) + "\n")
open(path, "w", encoding="utf-8").write("".join(out))
