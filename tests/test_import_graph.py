"""python/polylub has no import cycle, counting the imports inside functions too (issue 12)."""

import ast
import os

PKG = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python", "polylub")


def _graph():
    mods = {f[:-3] for f in os.listdir(PKG) if f.endswith(".py")}
    g = {m: set() for m in mods}
    for m in mods:
        with open(os.path.join(PKG, m + ".py"), encoding="utf-8") as f:
            tree = ast.parse(f.read())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                if node.level == 1:
                    targets = [node.module] if node.module else [a.name for a in node.names]
                elif node.module and node.module.startswith("polylub."):
                    targets = [node.module.split(".")[1]]
                elif node.module == "polylub":
                    targets = [a.name for a in node.names]
                else:
                    targets = []
            elif isinstance(node, ast.Import):
                targets = [a.name.split(".")[1] for a in node.names if a.name.startswith("polylub.")]
            else:
                continue
            g[m].update(t.split(".")[0] for t in targets if t and t.split(".")[0] in mods and t.split(".")[0] != m)
    return g


def _cycle(g):
    state, stack = {}, []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for n in sorted(g[m]):
            if state.get(n) == 1:
                return stack[stack.index(n):] + [n]
            if n not in state:
                c = visit(n)
                if c:
                    return c
        stack.pop()
        state[m] = 2
        return None

    for m in sorted(g):
        if m not in state:
            c = visit(m)
            if c:
                return c
    return None


def test_graph_sees_the_package():
    g = _graph()
    assert {"sweep", "plots", "flowcurve", "cli", "simulation"} <= set(g)
    assert "flowcurve" in g["sweep"] and "flowcurve" in g["plots"]


def test_no_import_cycle():
    assert _cycle(_graph()) is None, " -> ".join(_cycle(_graph()))


def test_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None
