"""The house's rules, checked on the code itself: rooms import only from the rooms above them, the web layer's
pages do not import its API routers, and no module reaches for another's private names."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "webapp"
# A room imports from the rooms before it in this order, never from one after it (docs/layout.md).
ROOMS = ["agents", "society", "contracts", "monitor", "acts", "coach", "gamecontroller", "ingest", "recognition"]
ROOMS += ["pitch", "web"]


def _imports(path: Path):
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "webapp":
            if node.module == "webapp":
                yield node.lineno, [f"webapp.{a.name}" for a in node.names], []
            else:
                yield node.lineno, [node.module], [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            yield node.lineno, [a.name for a in node.names if a.name.startswith("webapp.")], []


def _modules():
    return sorted(p for p in ROOT.rglob("*.py") if "__pycache__" not in p.parts)


def test_rooms_import_only_the_rooms_above_them():
    wrong = []
    for path in _modules():
        room = path.relative_to(ROOT).parts[0].removesuffix(".py")
        if room not in ROOMS:
            continue  # the foundation (models, store, db, errors, ...) serves every room
        for line, modules, _ in _imports(path):
            for module in modules:
                other = module.split(".")[1]
                if other in ROOMS and ROOMS.index(other) > ROOMS.index(room):
                    wrong.append(f"{path.relative_to(ROOT)}:{line}: {room} imports {module}")
    assert wrong == []


def test_pages_do_not_import_api_routers():
    pages = ROOT / "web" / "pages"
    wrong = [
        f"{path.name}:{line}: {module}"
        for path in sorted(pages.glob("*.py"))
        for line, modules, _ in _imports(path)
        for module in modules
        if module.startswith("webapp.web.api")
    ]
    assert wrong == []


def test_no_module_uses_a_private_name_of_another():
    wrong = []
    for path in _modules():
        tree = ast.parse(path.read_text())
        modules = set()
        for line, _, names in _imports(path):
            for name in names:
                if name.startswith("_") and not name.startswith("__"):
                    wrong.append(f"{path.relative_to(ROOT)}:{line}: imports {name}")
                modules.add(name)
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Name)
                and node.value.id in modules
                and node.attr.startswith("_")
                and not node.attr.startswith("__")
            ):
                wrong.append(f"{path.relative_to(ROOT)}:{node.lineno}: {node.value.id}.{node.attr}")
    assert wrong == []


# A third party's private attributes the product reads, each held by a contract test against a pinned version.
PINNED_PRIVATE = {
    ("pitch/service.py", "_websock_server"): "tests/pitch/test_viser_contract.py",
    ("pitch/service.py", "_live_connections"): "tests/pitch/test_viser_contract.py",
}


def test_no_module_reads_a_third_partys_private_attributes():
    """`x._name` where nothing of the product defines `_name` (a function, class, argument, name or attribute set
    anywhere in webapp) reaches into another library; only the pinned hooks above may, each with its contract."""
    trees = {path: ast.parse(path.read_text()) for path in _modules()}
    ours: set[str] = set()
    for tree in trees.values():
        for n in ast.walk(tree):
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                ours.add(n.name)
            elif isinstance(n, ast.Attribute) and isinstance(n.ctx, ast.Store):
                ours.add(n.attr)
            elif isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store):
                ours.add(n.id)
            elif isinstance(n, ast.arg):
                ours.add(n.arg)
            elif isinstance(n, ast.alias):
                ours.add(n.asname or n.name.split(".")[-1])
    found = {
        (str(path.relative_to(ROOT)), n.attr)
        for path, tree in trees.items()
        for n in ast.walk(tree)
        if isinstance(n, ast.Attribute)
        and n.attr.startswith("_")
        and not n.attr.startswith("__")
        and n.attr not in ours
    }
    assert found == set(PINNED_PRIVATE)
    for contract in set(PINNED_PRIVATE.values()):
        assert (ROOT.parent / contract).exists()
