#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""List the places in tests/ that read or write a field of an opaque instance.

The instance structs whose header calls them opaque (fja_app_t, fja_ctrl_t,
fja_ident_t, fja_sensor_mon_t but for its peak_* margins, and fja_enc_t,
"read it through the accessors below") are read through their accessors.
This runs clang's JSON AST dump (clang -fsyntax-only) on every tests/
translation unit of the given compile_commands.json files and prints each
member expression whose object has one of those types, once per chain
(app.sup.mon.x is one place), then the count.  From the source tree:

  /usr/bin/python3 tools/opaque_access.py [-j N] build/host/compile_commands.json \
      build/fuzz/compile_commands.json

(build/fuzz needs only `cmake --preset fuzz`: tests/fuzz is configured
there alone).  A plain configuration, input, output or telemetry struct is
not opaque.
"""
import json, os, subprocess, sys
from concurrent.futures import ThreadPoolExecutor

OPAQUE = {  # type name -> fields the header makes public
    'fja_app_t': set(),
    'fja_ctrl_t': set(),
    'fja_enc_t': set(),
    'fja_ident_t': set(),
    'fja_sensor_mon_t': {'peak_joint_nm', 'peak_motor_nm', 'peak_disagree_nm'},
}

def type_name(node):
    t = node.get('type', {})
    for k in ('qualType', 'desugaredQualType'):
        q = t.get(k, '')
        q = q.replace('const ', '').replace('volatile ', '').replace('*', '').strip()
        if q in OPAQUE:
            return q
    return None

def strip(n):
    while n.get('kind') in ('ImplicitCastExpr', 'ParenExpr') and n.get('inner'):
        n = n['inner'][0]
    return n

def scan(root, out):
    state = {'file': None, 'line': None}
    def loc(d):
        if 'spellingLoc' in d:
            loc(d['spellingLoc'])
            if 'expansionLoc' in d: loc(d['expansionLoc'])
            return dict(d['spellingLoc'], file=d['spellingLoc'].get('_f'), line=d['spellingLoc'].get('_l'))
        if 'file' in d: state['file'] = d['file']
        if 'line' in d: state['line'] = d['line']
        d['_f'] = state['file']; d['_l'] = state['line']
        return d
    def walk(n):
        if isinstance(n, list):
            for x in n: walk(x)
            return
        if not isinstance(n, dict):
            return
        here = None
        for k, v in list(n.items()):
            if k == 'loc' and isinstance(v, dict) and v:
                here = loc(v)
            elif k == 'range' and isinstance(v, dict):
                b = loc(v['begin']) if v.get('begin') else None
                if v.get('end'): loc(v['end'])
                if b is not None: n['_begin'] = b
            elif k == 'inner':
                pass
            elif isinstance(v, (dict, list)) and k not in ('type',):
                walk(v)
        if n.get('kind') == 'MemberExpr' and n.get('inner'):
            base = strip(n['inner'][0])
            t = type_name(base)
            if t and n.get('name') not in OPAQUE[t]:
                b = n.get('_begin') or here
                f = b.get('_f') or b.get('file')
                out.add((f, b.get('_l') or b.get('line'), b.get('offset'), t, n.get('name')))
        if 'inner' in n:
            walk(n['inner'])
    walk(root)

def run(entry):
    f = entry['file']
    args = entry.get('arguments') or entry['command'].split()
    # drop output and compile-only flags, keep the rest
    a, skip = [], False
    for x in args[1:]:
        if skip: skip = False; continue
        if x in ('-o', '-MF', '-MT', '-MQ'): skip = True; continue
        if x in ('-c',) or x.startswith('-MD') or x.startswith('-MMD') or x == f: continue
        if x.startswith('-fsanitize') or x.startswith('-fprofile') or x.startswith('-W'): continue
        a.append(x)
    cmd = ['clang', '-fsyntax-only', '-Wno-everything', '-Xclang', '-ast-dump=json'] + a + [f]
    p = subprocess.run(cmd, cwd=entry['directory'], capture_output=True)
    if not p.stdout:
        sys.stderr.write('failed: %s\n%s\n' % (f, p.stderr.decode()[:500]))
        return set()
    out = set()
    scan(json.loads(p.stdout), out)
    return out

def main():
    args = sys.argv[1:]
    jobs = 1  # each worker holds one AST in memory: several GB for the larger tests
    if args[:1] == ['-j'] and len(args) > 1:
        jobs, args = int(args[1]), args[2:]
    ccs = args or ['build/host/compile_commands.json']
    root = os.path.abspath('.')
    tests = os.path.join(root, 'tests') + os.sep
    entries = [e for cc in ccs for e in json.load(open(cc)) if os.path.abspath(os.path.join(e['directory'], e['file'])).startswith(tests)]
    seen_files = {}
    for e in entries:
        seen_files.setdefault(e['file'], e)
    hits = set()
    with ThreadPoolExecutor(jobs) as ex:
        for r in ex.map(run, seen_files.values()):
            hits |= r
    rows = {}
    for f, line, off, t, name in hits:
        if not f: continue
        f = os.path.relpath(os.path.abspath(f), root)
        if not f.startswith('tests' + os.sep): continue
        rows[(f, off)] = (f, line, t, name)
    # one row per chain: its members share the chain's first offset
    for (f, off), (_, line, t, name) in sorted(rows.items(), key=lambda kv: (kv[0][0], kv[1][1])):
        print('%s:%s: %s.%s' % (f, line, t, name))
    print('%d places in %d translation units' % (len(rows), len(seen_files)))

main()
