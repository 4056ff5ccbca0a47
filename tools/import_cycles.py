#!/usr/bin/env python3
"""Lists the import cycles between the files of a Rust crate: files that, by the paths
they name, depend on each other. Exit status 1 when there is one.

    python3 tools/import_cycles.py [--graph] [SRC_DIR]     (default: src)
    python3 tools/import_cycles.py --self-test             (the checks on known answers)

An edge goes from a file to the file that defines what one of its paths names: a `use`
item, or a path written in the code (`crate::scene::Scene`, `super::encode`,
`culling::facing_runs` where `culling` is a child module or a name imported). A name a
module only re-exports (`pub use gpu::Skips`) is followed to the file that defines it, so
a facade (`render/mod.rs`) is not itself a cycle. `mod x;` declares a child and is not
an edge. Paths into other crates (std, wgpu) are not followed. Inline modules
(`mod tests { .. }`) count as their file. `--graph` prints every edge.

It reads paths, not types: a method called on a value of another file's type is not seen.
So it also lists every inherent `impl` of a type outside the file that defines it: a type
is implemented in one file, and a call to its methods is an edge to that file.
"""
import os
import re
import sys

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
KEYWORDS = {"crate", "super", "self", "Self"}
DEFINITION = re.compile(
    r"\b(?:fn|struct|enum|trait|type|const|static|union|mod)\s+(" + IDENT + r")|"
    r"\bmacro_rules!\s*(" + IDENT + r")"
)
PATH = re.compile(r"(?<![A-Za-z0-9_:])(" + IDENT + r")((?:\s*::\s*" + IDENT + r")+)")


def strip(text):
    """The code without comments, strings and char literals (each replaced by spaces, so
    line numbers stay)."""
    out, i, n = [], 0, len(text)
    blank = lambda s: re.sub(r"[^\n]", " ", s)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(blank(text[i:j]))
            i = j
        elif re.match(r'b?r(#*)"', text[i:i + 260]) and (i == 0 or not re.match(r"[A-Za-z0-9_]", text[i - 1])):
            m = re.match(r'b?r(#*)"', text[i:])
            close = '"' + m.group(1)
            j = text.find(close, i + m.end())
            j = n if j < 0 else j + len(close)
            out.append(blank(text[i:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(blank(text[i:j + 1]))
            i = j + 1
        elif c == "'":
            m = re.match(r"'(\\(x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]+\}|.)|[^\\'])'", text[i:])
            if m:
                out.append(" " * m.end())
                i += m.end()
            else:
                out.append(c)  # a lifetime
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


class Module:
    def __init__(self, path, file):
        self.path = path  # segments from the crate root
        self.file = file
        self.defs = set()
        self.imports = {}  # name -> (segments as written, line)
        self.globs = []  # (segments as written, line)
        self.refs = []  # (segments as written, line)
        self.children = set()
        self.impls = []  # (type name as written, line) of inherent impls


def use_items(tree):
    """The (segments, alias) pairs of a use tree such as `a::{b, c::d as e, f::*}`."""
    tree = re.sub(r"\s*([{},]|::)\s*", r"\1", tree.strip())
    items = []

    def walk(prefix, text):
        parts, depth, start = [], 0, 0
        for k, ch in enumerate(text):
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
            elif ch == "," and depth == 0:
                parts.append(text[start:k])
                start = k + 1
        parts.append(text[start:])
        for part in filter(None, parts):
            brace = part.find("{")
            if brace >= 0:
                head = [s for s in part[:brace].split("::") if s]
                walk(prefix + head, part[brace + 1:part.rfind("}")])
                continue
            alias = None
            if re.search(r"\sas\s", part):
                part, alias = [s.strip() for s in re.split(r"\s+as\s+", part, maxsplit=1)]
            segs = prefix + [s for s in part.split("::") if s]
            if segs and segs[-1] == "self":
                segs = segs[:-1]
            items.append((segs, alias))

    walk([], tree.lstrip(":"))
    return items


def parse(file, path, modules):
    """Fills `modules` with the file's module and its inline modules."""
    text = strip(open(file, encoding="utf-8").read())
    line_of = lambda pos: text.count("\n", 0, pos) + 1
    top = modules.setdefault(tuple(path), Module(list(path), file))
    # Inline modules: `mod name {` opens a scope that ends at its matching brace.
    scopes = [(top, -1)]
    depth = 0
    spans = []  # (start, end, module)
    pos = 0
    for m in re.finditer(r"\bmod\s+(" + IDENT + r")\s*([;{])|[{}]", text):
        if m.group(0) == "{":
            depth += 1
        elif m.group(0) == "}":
            if scopes[-1][1] == depth:
                module, _ = scopes.pop()
                spans.append((module, m.end()))
            depth -= 1
        else:
            name, kind = m.group(1), m.group(2)
            parent = scopes[-1][0]
            parent.defs.add(name)
            parent.children.add(name)
            if kind == "{":
                depth += 1
                inner = modules.setdefault(
                    tuple(parent.path + [name]), Module(parent.path + [name], file)
                )
                spans.append((inner, m.start()))
                scopes.append((inner, depth))
    # Which module each position belongs to: the innermost inline module around it.
    opened = {}
    intervals = []
    for module, at in spans:
        if module in opened:
            intervals.append((opened.pop(module), at, module))
        else:
            opened[module] = at

    def module_at(at):
        best = top
        for start, end, module in intervals:
            if start <= at < end and len(module.path) > len(best.path):
                best = module
        return best

    uses = []
    for m in re.finditer(r"\buse\s+([^;]+);", text):
        module = module_at(m.start())
        uses.append((m.start(), m.end()))
        for segs, alias in use_items(m.group(1)):
            if not segs:
                continue
            if segs[-1] == "*":
                module.globs.append((segs[:-1], line_of(m.start())))
            else:
                module.imports[alias or segs[-1]] = (segs, line_of(m.start()))
    for m in DEFINITION.finditer(text):
        module_at(m.start()).defs.add(m.group(1) or m.group(2))
    for m in re.finditer(r"\bimpl\b(?:\s*<[^{;]*?>)?\s+([A-Za-z_][A-Za-z0-9_:]*)[^{;]*\{", text):
        if re.search(r"\bfor\b", m.group(0)):
            continue
        module_at(m.start()).impls.append((m.group(1).split("::"), line_of(m.start())))
    for m in PATH.finditer(text):
        if any(s <= m.start() < e for s, e in uses):
            continue
        segs = [m.group(1)] + [s.strip() for s in m.group(2).split("::") if s.strip()]
        module_at(m.start()).refs.append((segs, line_of(m.start())))


def absolute(module, segs, modules):
    """`segs` as written in `module`, from the crate root; None for another crate."""
    here = list(module.path)
    head = segs[0]
    if head == "crate":
        return segs[1:]
    if head in ("self", "Self"):
        return here + segs[1:] if head == "self" else None
    if head == "super":
        k = 0
        while k < len(segs) and segs[k] == "super":
            here, k = here[:-1], k + 1
        return here + segs[k:]
    if head in module.children:
        return here + segs
    if head in module.imports:
        target = absolute(module, module.imports[head][0], modules)
        return None if target is None else target + segs[1:]
    return None  # std, wgpu, a local variable's field


def resolve(segs, modules, seen=()):
    """The module that defines what the absolute path `segs` names."""
    current = modules.get(())
    for k, seg in enumerate(segs):
        child = modules.get(tuple(current.path + [seg]))
        if child is not None:
            current = child
            continue
        if seg in current.defs:
            return current
        key = (tuple(current.path), seg)
        if key in seen:
            return current
        if seg in current.imports:
            target = absolute(current, current.imports[seg][0], modules)
            if target is None:
                return current
            return resolve(target + segs[k + 1:], modules, seen + (key,))
        for glob, _ in current.globs:
            base = absolute(current, glob, modules)
            if base is None:
                continue
            found = resolve(base + segs[k:], modules, seen + (key,))
            if found is not None and seg in found.defs:
                return found
        return current
    return current


def read_modules(src):
    """Every module of the crate under `src` (the library's: main.rs is another crate)."""
    modules = {}
    for directory, _, files in os.walk(src):
        for name in sorted(files):
            if not name.endswith(".rs") or (directory == src and name == "main.rs"):
                continue
            file = os.path.join(directory, name)
            rel = os.path.relpath(file, src)[:-3].split(os.sep)
            if rel[-1] in ("mod", "lib"):
                rel = rel[:-1]
            parse(file, rel, modules)
    return modules


def graph(src):
    modules = read_modules(src)
    edges = {}
    for module in list(modules.values()):
        written = [(s, line) for s, line in module.imports.values()]
        written += module.globs + module.refs
        for segs, line in written:
            target = absolute(module, segs, modules)
            if target is None:
                continue
            found = resolve(target, modules)
            if found is None or found.file == module.file:
                continue
            edges.setdefault(module.file, {}).setdefault(found.file, (line, "::".join(segs)))
    return edges


def split_impls(src):
    """Inherent `impl` blocks in a file other than the one that defines their type."""
    modules = read_modules(src)
    found = []
    for module in modules.values():
        for segs, line in module.impls:
            if len(segs) == 1 and segs[0] in module.defs:
                continue
            target = absolute(module, segs, modules) if segs[0] in module.imports or segs[0] in KEYWORDS else None
            owner = resolve(target, modules) if target else None
            if owner is not None and owner.file != module.file:
                found.append(f"{module.file}:{line}: impl {'::'.join(segs)} (defined in {owner.file})")
    return found


def cycles(edges):
    """Strongly connected components of more than one file (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


SELF_TEST = {
    # A facade re-exporting its children, whose children use each other one way: clean.
    "clean": {
        "lib.rs": "mod a;\npub mod b;\n",
        "a/mod.rs": "mod x;\nmod y;\npub use x::X;\npub use y::Y;\n",
        "a/x.rs": "pub struct X;\nimpl X { fn f() {} }\n",
        "a/y.rs": "use super::X;\npub struct Y(X);\n",
        "b.rs": "use crate::a::Y;\nfn g(_: Y) { let _ = std::mem::size_of::<u8>(); }\n",
    },
    # Two files naming each other: one by `use`, one by a path in the code.
    "cycle": {
        "lib.rs": "mod a;\nmod b;\n",
        "a.rs": "use crate::b::B;\npub struct A(B);\n",
        "b.rs": "pub struct B;\nfn f() -> usize { std::mem::size_of::<crate::a::A>() }\n",
    },
    # A child that names its parent's own item, while the parent uses the child.
    "parent": {
        "lib.rs": "mod p;\n",
        "p/mod.rs": "mod c;\npub struct P;\nfn f() { c::g() }\n",
        "p/c.rs": "pub fn g() { let _ = super::P; }\n",
    },
    # A type implemented in a second file.
    "split": {
        "lib.rs": "mod t;\nmod u;\n",
        "t.rs": "pub struct T;\n",
        "u.rs": "use crate::t::T;\nimpl T { fn f(&self) {} }\n",
    },
}


def self_test():
    """Runs the checks on small trees of known answers; exit 1 if one is wrong."""
    import tempfile
    wrong = []
    for name, files in SELF_TEST.items():
        with tempfile.TemporaryDirectory() as root:
            for rel, text in files.items():
                os.makedirs(os.path.dirname(os.path.join(root, rel)) or root, exist_ok=True)
                open(os.path.join(root, rel), "w").write(text)
            found = len(cycles(graph(root))) + len(split_impls(root))
        if (found > 0) != (name != "clean"):
            wrong.append(f"{name}: {found} finding(s)")
    print("self-test: " + ("; ".join(wrong) if wrong else "every known answer found"))
    return 1 if wrong else 0


def main():
    args = sys.argv[1:]
    if args == ["--self-test"]:
        return self_test()
    show = "--graph" in args
    args = [a for a in args if a != "--graph"]
    src = args[0] if args else "src"
    edges = graph(src)
    if show:
        for a in sorted(edges):
            for b, (line, what) in sorted(edges[a].items()):
                print(f"{a}:{line} -> {b} ({what})")
    found = cycles(edges)
    for component in found:
        print("import cycle between " + ", ".join(component) + ":")
        for a in component:
            for b, (line, what) in sorted(edges.get(a, {}).items()):
                if b in component:
                    print(f"  {a}:{line} uses {what} from {b}")
    if not found:
        print(f"no import cycle between the files of {src}")
    split = split_impls(src)
    for line in split:
        print("a type implemented outside its own file: " + line)
    return 1 if found or split else 0


if __name__ == "__main__":
    sys.exit(main())
