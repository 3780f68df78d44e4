#!/usr/bin/env python3
"""The README's reproduction table: write it from a reproduction's summary.json, or check it against one.

  python3 readme_table.py write README.md SUMMARY.json   # replace the block between the markers
  python3 readme_table.py check README.md SUMMARY.json   # exit 1 if a row or a number differs

The block lies between '<!-- reproduction:begin -->' and '<!-- reproduction:end -->'. The check compares
every number of every row, allowing 3% relative + 0.02 absolute: the reproduction is deterministic (fixed
seeds, results independent of the thread count), so only floating-point differences between machines and
builds move its Monte Carlo figures, far less than their standard errors.
"""
import json
import re
import sys

BEGIN, END = "<!-- reproduction:begin -->", "<!-- reproduction:end -->"
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def table(summary):
    lines = ["| system | the paper | ours |", "| --- | --- | --- |"]
    for r in summary:
        lines.append("| %s | %s | %s |" % (r["system"], r["paper"], r["ours"]))
    return "\n".join(lines)


def block(text):
    a, b = text.find(BEGIN), text.find(END)
    if a < 0 or b < a:
        sys.exit("readme_table: the README has no '%s' ... '%s' block" % (BEGIN, END))
    return a + len(BEGIN), b


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("write", "check"):
        sys.exit(__doc__)
    mode, readme, summary_path = sys.argv[1:]
    text = open(readme).read()
    summary = json.load(open(summary_path))
    a, b = block(text)
    if mode == "write":
        open(readme, "w").write(text[:a] + "\n" + table(summary) + "\n" + text[b:])
        return
    have = [l for l in text[a:b].strip().splitlines()[2:]]
    want = table(summary).splitlines()[2:]
    bad = 0
    if len(have) != len(want):
        print("README table has %d rows, the reproduction %d" % (len(have), len(want)))
        bad += 1
    for h, w in zip(have, want):
        if NUMBER.sub("#", h) != NUMBER.sub("#", w):
            print("row differs:\n  README:       %s\n  reproduction: %s" % (h, w))
            bad += 1
            continue
        for x, y in zip(NUMBER.findall(h), NUMBER.findall(w)):
            x, y = float(x), float(y)
            if abs(x - y) > 0.03 * abs(y) + 0.02:
                print("number differs (README %g, reproduction %g) in:\n  %s" % (x, y, w))
                bad += 1
    print("README table: %d rows checked, %d differences" % (len(want), bad))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
