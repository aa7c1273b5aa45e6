#!/usr/bin/env python3
"""func_lengths.py [--top N] [--limit L] DIR... - the longest C functions.

Finds top-level function definitions in .c files (a line at brace depth 0
that opens a body after a parameter list) and prints the N longest, with
their line counts from the opening line of the signature to the closing
brace.  With --limit L it also prints how many exceed L lines.  Comments
and string literals are skipped when counting braces.  A reading aid for
reviews (Power of Ten: functions under about 60 lines), not a parser.
"""
import argparse
import os
import re
import sys


def strip(src):
    """Source with comments and string/char literals blanked, newlines kept."""
    out = []
    i, n = 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith('/*', i):
            j = src.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', src[i:j]))
            i = j
        elif src.startswith('//', i):
            j = src.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i))
            i = j
        elif c in '"\'':
            j = i + 1
            while j < n and src[j] != c:
                j += 2 if src[j] == '\\' else 1
            out.append(c + re.sub(r'[^\n]', ' ', src[i + 1:j]) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return ''.join(out)


NAME = re.compile(r'([A-Za-z_]\w*)\s*\([^;{}]*\)\s*(?:__attribute__\s*\(\(.*?\)\)\s*)*$', re.S)


def functions(path):
    text = strip(open(path, encoding='utf-8', errors='replace').read())
    lines = text.split('\n')
    depth, start, name, res = 0, None, None, []
    head = []
    for ln, line in enumerate(lines, 1):
        if line.lstrip().startswith('#'):
            head = []
            continue
        for ch in line:
            if ch == '{':
                if depth == 0:
                    sig = ' '.join(h for _, h in head) + ' ' + line[:line.index('{')]
                    m = NAME.search(sig.strip())
                    if m and m.group(1) not in ('if', 'for', 'while', 'switch', 'return', 'sizeof'):
                        name = m.group(1)
                        start = next((l for l, h in head if h.strip()), ln)
                    else:
                        name = None
                depth += 1
            elif ch == '}':
                depth -= 1
                if depth == 0 and name:
                    res.append((ln - start + 1, name, path, start))
                    name = None
                if depth == 0:
                    head = []
        if depth == 0:
            if line.strip().endswith(';') or line.strip() == '}' or not line.strip():
                head = []
            else:
                head.append((ln, line))
                head = head[-8:]
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('dirs', nargs='+')
    ap.add_argument('--top', type=int, default=20)
    ap.add_argument('--limit', type=int, default=60)
    a = ap.parse_args()
    allf = []
    for d in a.dirs:
        for root, _, files in os.walk(d):
            for f in sorted(files):
                if f.endswith('.c'):
                    allf += functions(os.path.join(root, f))
    allf.sort(key=lambda r: (-r[0], r[2], r[3]))
    for n, name, path, start in allf[:a.top]:
        print(f'{n:5d}  {name}  {path}:{start}')
    over = sum(1 for r in allf if r[0] > a.limit)
    print(f'{len(allf)} functions, {over} over {a.limit} lines')


if __name__ == '__main__':
    sys.exit(main())
