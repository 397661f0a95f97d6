"""row.py DIR...: one line per architecture and phase: forward / backward / left / right impulses [N s]"""
import csv, sys, collections
for d in sys.argv[1:]:
    best = collections.defaultdict(dict)
    for line in open(f"{d}/pushes.md"):
        if line.startswith("## "): phase = line.split()[1]
        if line.startswith("| ") and "N)" in line:
            c = [x.strip() for x in line.strip().strip("|").split("|")]
            best[(c[0], phase)] = [x.split()[0] for x in c[1:5]]
    for (a, ph), v in best.items(): print(f"{d:28s} {a:24s} {ph:15s} " + " / ".join(v))
