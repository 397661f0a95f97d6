import re, sys
def table(p, arch):
    out={};sec=None
    for l in open(p):
        if l.startswith('## '): sec=l.split()[1]
        vals=re.findall(r'([0-9.]+) \([0-9.]+ N\)', l) if l.startswith(f'| {arch} |') else []
        if vals and sec: out.setdefault(sec, vals)
    return out
for p in sys.argv[2:]: print(p, table(p, sys.argv[1]))
