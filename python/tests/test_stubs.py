"""The type stubs cover the native module, and every public call has a docstring."""
from __future__ import annotations

import ast
from pathlib import Path

import grainwave
from grainwave import _grainwave

STUB = Path(grainwave.__file__).with_name("_grainwave.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            members = set()
            if isinstance(node, ast.ClassDef):
                members = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
                members |= {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
            names[node.name] = members
        elif isinstance(node, ast.AnnAssign):
            names[node.target.id] = set()
    return names


def test_every_native_name_has_a_stub():
    stubs = stub_names()
    native = {n for n in dir(_grainwave) if not n.startswith("_") or n == "__version__"}
    missing = sorted(n for n in native if n not in stubs)
    assert not missing, f"add to _grainwave.pyi: {missing}"
    for cls in ("Scenario", "Run", "Record", "Video"):
        obj = getattr(_grainwave, cls)
        public = {m for m in dir(obj) if not m.startswith("_")}
        absent = sorted(public - stubs[cls])
        assert not absent, f"{cls}: add to _grainwave.pyi: {absent}"


def test_every_public_call_is_documented():
    for mod in (grainwave, grainwave.signal, grainwave.video):
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name)
            if callable(obj):
                assert obj.__doc__ and obj.__doc__.strip(), f"{mod.__name__}.{name} has no docstring"
