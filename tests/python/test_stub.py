"""The type stub src/python/gesture.pyi (copied beside the module) against the module: the same public names,
the same parameters in the same order, and a docstring for everything public."""

import ast
import inspect
import os
import re

import pytest

import gesture
from conftest import ROOT, has_render

STUB = os.path.join(ROOT, "src", "python", "gesture.pyi")
STUB_ONLY = {"os", "Any", "Optional", "Sequence", "Union", "overload", "np", "npt", "PathLike"}
GL_ONLY = {"render", "Render"}


def stub_tree():
    with open(STUB) as f:
        return ast.parse(f.read())


def stub_names(body):
    names = {}
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.setdefault(node.name, []).append(node)
        elif isinstance(node, ast.AnnAssign):
            names.setdefault(node.target.id, []).append(node)
    return names


def stub_parameters(function):
    args = function.args
    return [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs if a.arg != "self"]


def module_parameters(function, name):
    """Every signature pybind11 lists in the docstring ("name(a: int, b: str = 'x') -> ..."), one per overload."""
    doc = getattr(function, "__doc__", "") or ""
    signatures = []
    for line in doc.splitlines():
        match = re.match(rf"^(?:\d+\. )?{name}\((.*)\) ->", line)
        if not match:
            continue
        params, depth, current = [], 0, ""
        for c in match.group(1) + ",":
            if c in "([{":
                depth += 1
            elif c in ")]}":
                depth -= 1
            if c == "," and depth == 0:
                if current.strip():
                    params.append(current.strip().split(":")[0].strip())
                current = ""
            else:
                current += c
        signatures.append([p for p in params if p != "self"])
    return signatures


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_the_stub_is_installed_beside_the_module():
    beside = os.path.join(os.path.dirname(gesture.__file__), "gesture.pyi")
    with open(beside) as a, open(STUB) as b:
        assert a.read() == b.read(), "rebuild: the copy beside the module is stale"


def test_the_same_public_names():
    stub = public(stub_names(stub_tree().body)) - STUB_ONLY
    module = public(dir(gesture))
    if not has_render():
        stub -= GL_ONLY
    assert sorted(module) == sorted(stub)


def test_the_same_parameters():
    for name, nodes in stub_names(stub_tree().body).items():
        # Error is a Python class: test_the_python_defined_class_matches
        if name in STUB_ONLY or name.startswith("_") or not hasattr(gesture, name) or name == "Error":
            continue
        if isinstance(nodes[0], ast.FunctionDef):
            assert module_parameters(getattr(gesture, name), name) == [stub_parameters(n) for n in nodes], name
        elif isinstance(nodes[0], ast.ClassDef):
            cls = getattr(gesture, name)
            members = stub_names(nodes[0].body)
            assert public(members) == public(vars(cls)), name
            for member, member_nodes in members.items():
                node = member_nodes[0]
                if member.startswith("_") or not isinstance(node, ast.FunctionDef):
                    continue
                if any(isinstance(d, ast.Name) and d.id == "property" for d in node.decorator_list):
                    assert isinstance(inspect.getattr_static(cls, member), property), f"{name}.{member}"
                    continue
                assert module_parameters(getattr(cls, member), member) == [stub_parameters(node)], f"{name}.{member}"


def test_everything_public_has_a_docstring():
    tree = stub_tree()
    assert ast.get_docstring(tree)
    for name, nodes in stub_names(tree.body).items():
        if name in STUB_ONLY or name.startswith("_") or isinstance(nodes[0], ast.AnnAssign):
            continue
        for node in nodes:
            assert ast.get_docstring(node), name
        if isinstance(nodes[0], ast.ClassDef):
            for member, member_nodes in stub_names(nodes[0].body).items():
                if not member.startswith("_") and isinstance(member_nodes[0], ast.FunctionDef):
                    assert ast.get_docstring(member_nodes[0]), f"{name}.{member}"
        if hasattr(gesture, name):
            assert getattr(gesture, name).__doc__, name
    assert gesture.__doc__


@pytest.mark.parametrize("name", ["Error"])
def test_the_python_defined_class_matches(name):
    stub_init = next(n for n in stub_names(stub_tree().body)[name][0].body
                     if isinstance(n, ast.FunctionDef) and n.name == "__init__")
    assert list(inspect.signature(getattr(gesture, name).__init__).parameters)[1:] == stub_parameters(stub_init)
