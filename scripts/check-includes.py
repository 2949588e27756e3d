#!/usr/bin/env python3
"""The include graph's rules, checked over the tracked sources (make lint runs this):
- no include cycles among the project's headers;
- every project include is spelt "atelier/<module>/name.hpp" (a public header) or is a bare
  name found beside the including file (its own library's src/ or the test's folder);
- a library includes only the modules it may depend on (the layers of docs/ARCHITECTURE.md).
The build already refuses most violations (each library sees only its dependencies' include
roots); this names them in one line each, and catches cycles, which the build does not."""
import os, re, subprocess, sys

ROOT = subprocess.check_output(['git', 'rev-parse', '--show-toplevel'], text=True).strip()
os.chdir(ROOT)
# module -> the modules its sources may include (besides itself).
ALLOWED = {
    'core': set(),
    'import': {'core'},
    'media': {'core'},
    'gl': {'core'},
    'service': {'core', 'media'},
    'importers': {'core', 'import'},
    'pool': {'core', 'media', 'gl', 'service'},
    'http': {'core'},
    'api': {'core', 'media', 'import', 'http', 'service', 'importers'},
}
FOLDERS = {'renderer/core': 'core', 'renderer/import': 'import', 'renderer/media': 'media',
           'renderer/gl': 'gl', 'engine/service': 'service', 'engine/importers': 'importers',
           'engine/pool': 'pool', 'server/http': 'http', 'server/api': 'api'}
INC = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)

def module_of(path):
    for folder, mod in FOLDERS.items():
        if path.startswith(folder + '/'):
            return mod
    return None

def resolve(includer, name):
    m = re.match(r'atelier/(\w+)/(.+)$', name)
    if m:
        for folder, mod in FOLDERS.items():
            if mod == m.group(1):
                p = os.path.join(folder, 'include', name)
                return p if os.path.isfile(p) else None
        return None
    p = os.path.normpath(os.path.join(os.path.dirname(includer), name))
    if os.path.isfile(p):
        return p
    if includer.startswith('cli/') and os.path.isfile(os.path.join('cli', name)):
        return os.path.join('cli', name)  # the CLI's include root is cli/
    mod = module_of(includer)
    if mod:  # a private header of the includer's own library, from src/styles/ for example
        folder = [f for f, m2 in FOLDERS.items() if m2 == mod][0]
        p = os.path.join(folder, 'src', name)
        if os.path.isfile(p):
            return p
    return None

files = [f for f in subprocess.check_output(['git', 'ls-files'], text=True).split()
         if f.endswith(('.cpp', '.hpp', '.c')) and not f.startswith('tests/fuzz/c')]
problems, graph = [], {}
for f in files:
    text = open(f, encoding='utf-8', errors='replace').read()
    deps = []
    for name in INC.findall(text):
        p = resolve(f, name)
        mod, target = module_of(f), None
        if p is None:
            if not f.startswith(('tests/', 'bench/')):  # tests name private dirs in CMake
                problems.append(f'{f}: "{name}" is not a public header nor one beside it')
            continue
        deps.append(p)
        target = module_of(p)
        if mod and target and target != mod and target not in ALLOWED[mod]:
            problems.append(f'{f}: includes {name}, but {mod} may not depend on {target}')
        if mod and target == mod and '/include/' not in p and '/include/' in f:
            problems.append(f'{f}: a public header includes the private {name}')
    graph[f] = deps

# Cycles among headers (depth-first search, each cycle reported once).
state, stack = {}, []
def visit(n):
    state[n] = 1
    stack.append(n)
    for d in graph.get(n, []):
        if not d.endswith('.hpp'):
            continue
        if state.get(d) == 1:
            problems.append('include cycle: ' + ' -> '.join(stack[stack.index(d):] + [d]))
        elif d not in state:
            visit(d)
    stack.pop()
    state[n] = 2
for n in sorted(graph):
    if n.endswith('.hpp') and n not in state:
        visit(n)

for p in problems:
    print('check-includes:', p)
headers = sum(1 for f in graph if f.endswith('.hpp'))
print(f'check-includes: {len(files)} files, {headers} headers, {len(problems)} problems')
sys.exit(1 if problems else 0)
