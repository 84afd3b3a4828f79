"""The type stubs (graspforce.pyi) name what the extension module has: every class and
function, every public method and property of each class, the keyword arguments of
solve_batch, and the same __all__."""

import ast
import inspect
from pathlib import Path

import graspforce as gf
import graspforce.graspforce as ext

STUB = Path(gf.__file__).with_name("graspforce.pyi")


def stub_tree():
    return ast.parse(STUB.read_text())


def test_the_stub_names_every_class_and_function():
    tree = stub_tree()
    stub = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    stub = {n for n in stub if not n.startswith("_") or n == "_panic_for_test"}
    module = {n for n in dir(ext) if not n.startswith("__") and (not n.startswith("_") or n == "_panic_for_test")}
    module.discard("graspforce")
    assert stub == module
    all_stub = next(
        ast.literal_eval(n.value) for n in tree.body
        if isinstance(n, ast.Assign) and any(getattr(t, "id", None) == "__all__" for t in n.targets)
    )
    assert sorted(all_stub) == sorted(gf.__all__)


def test_the_stub_names_every_member():
    tree = stub_tree()
    for node in tree.body:
        if not isinstance(node, ast.ClassDef) or node.name.startswith("_"):
            continue
        cls = getattr(ext, node.name)
        if issubclass(cls, BaseException):
            continue
        stub = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        real = {n for n in vars(cls) if not n.startswith("__") or n in ("__new__", "__len__", "__eq__")}
        real = {n for n in real if n != "_from_state"}
        stub.discard("__new__")
        real.discard("__new__")
        assert stub - {"__eq__", "__len__"} == real - {"__eq__", "__len__"}, node.name


def test_solve_batch_keywords():
    sig = inspect.signature(gf.Solver.solve_batch)
    assert [p for p in sig.parameters] == ["self", "W_ext", "outputs", "out"]
    assert sig.parameters["out"].kind is inspect.Parameter.KEYWORD_ONLY
