"""The type stubs name what the extension has, and its docstring examples run."""

import ast
import doctest
import inspect
from pathlib import Path

import pushing
from pushing import _pushing

STUB = Path(pushing.__file__).with_name("_pushing.pyi")


def stub_classes():
    tree = ast.parse(STUB.read_text())
    classes = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    members.add(item.target.id)
            classes[node.name] = members
    return classes


def public(cls):
    return {n for n in vars(cls) if not n.startswith("_") or n in ("__len__", "__bool__", "__getitem__", "__setitem__", "__contains__")}


def test_every_class_and_member_of_the_extension_is_in_the_stubs_and_no_more():
    stubs = stub_classes()
    module = {n for n, v in vars(_pushing).items() if inspect.isclass(v)}
    assert set(stubs) == module
    for name in module:
        cls = getattr(_pushing, name)
        if issubclass(cls, BaseException):
            continue
        assert public(cls) == stubs[name] - {"__init__"}, name


def test_the_docstring_examples_run():
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    examples = 0
    for name in pushing.__all__:
        obj = getattr(pushing, name)
        for test in finder.find(obj, name, globs=dict(vars(pushing))):
            examples += len(test.examples)
            runner.run(test)
    assert runner.failures == 0
    assert examples >= 6
