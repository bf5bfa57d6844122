"""`shoal/_native.pyi` types exactly what the extension holds: every class, function and
method the stubs name exists, every public one the extension has is typed, and each
function's parameters are the extension's own, by name and in order."""

import ast
import inspect
from pathlib import Path

import shoal._native as native

STUBS = Path(native.__file__).parent / "_native.pyi"


def stub_tree() -> ast.Module:
    return ast.parse(STUBS.read_text())


def public(names) -> set[str]:
    return {n for n in names if not n.startswith("__") or n in {"__init__", "__len__"}}


def parameters(node: ast.FunctionDef) -> list[str]:
    names = [a.arg for a in node.args.posonlyargs + node.args.args + node.args.kwonlyargs]
    return [n for n in names if n != "self"]


def runtime_parameters(obj) -> list[str] | None:
    try:
        signature = inspect.signature(obj)
    except (TypeError, ValueError):
        return None
    return [p for p in signature.parameters if p != "self"]


def test_every_stub_exists_and_every_public_name_is_typed():
    tree = stub_tree()
    stubbed = {n.name: n for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    stubbed |= {t.target.id: t for t in tree.body if isinstance(t, ast.AnnAssign)}
    have = {n for n in dir(native) if not n.startswith("__") or n == "__version__"}
    have -= {"shoal"}  # a module attribute pyo3 does not set; guard against nothing else
    assert set(stubbed) == have, f"typed only: {set(stubbed) - have}; untyped: {have - set(stubbed)}"
    for name, node in stubbed.items():
        if isinstance(node, ast.FunctionDef):
            assert parameters(node) == runtime_parameters(getattr(native, name)), name


def test_every_method_is_typed_with_its_parameters():
    for node in stub_tree().body:
        if not isinstance(node, ast.ClassDef):
            continue
        cls = getattr(native, node.name)
        typed = {f.name: f for f in node.body if isinstance(f, ast.FunctionDef)}
        fields = {a.target.id for a in node.body if isinstance(a, ast.AnnAssign)}
        for name in fields:
            assert hasattr(cls, name), f"{node.name}.{name} is typed but does not exist"
        runtime = public(n for n in vars(cls) if not n.startswith("_") or n in {"__init__", "__len__"})
        runtime |= {"__init__"} if "__init__" in typed else set()
        missing = {n for n in runtime if n not in typed and n not in fields and n != "__new__"}
        assert not missing, f"{node.name}: untyped {missing}"
        for name, f in typed.items():
            assert hasattr(cls, name), f"{node.name}.{name} is typed but does not exist"
            if name in {"__init__", "__len__"}:
                continue
            if any(isinstance(d, ast.Name) and d.id == "property" for d in f.decorator_list):
                continue
            expected = runtime_parameters(getattr(cls, name))
            if expected is not None:
                assert parameters(f) == expected, f"{node.name}.{name}: {parameters(f)} vs {expected}"
