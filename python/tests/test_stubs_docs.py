"""The type stubs match the compiled module; the public API is documented; the README's example runs."""

import ast
import importlib.machinery
import importlib.util
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import articheck
from articheck import _articheck
from conftest import REPO

STUB = Path(articheck.__file__).parent / "_articheck.pyi"


def stub_tree():
    assert STUB.is_file(), f"the stub is not installed beside the module: {STUB}"
    return ast.parse(STUB.read_text())


def test_stub_imports_as_a_module():
    loader = importlib.machinery.SourceFileLoader("_articheck_stub", str(STUB))
    spec = importlib.util.spec_from_file_location("_articheck_stub", STUB, loader=loader)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert callable(module.check) and isinstance(module.LoadError, type)


def params(args: ast.arguments):
    out = []
    pos = args.posonlyargs + args.args
    defaults = [None] * (len(pos) - len(args.defaults)) + list(args.defaults)
    for a, d in zip(pos, defaults):
        out.append((a.arg, "POSITIONAL_OR_KEYWORD", d))
    for a, d in zip(args.kwonlyargs, args.kw_defaults):
        out.append((a.arg, "KEYWORD_ONLY", d))
    return [(n, k, None if d is None else ast.literal_eval(d)) for n, k, d in out if n != "self"]


def signature(fn):
    sig = inspect.signature(fn)
    kinds = {inspect.Parameter.POSITIONAL_ONLY: "POSITIONAL_OR_KEYWORD"}
    return [
        (p.name, kinds.get(p.kind, p.kind.name), None if p.default is inspect.Parameter.empty else p.default)
        for p in sig.parameters.values()
        if p.name != "self"
    ]


def same(stub, native, where):
    assert [(n, k) for n, k, _ in stub] == [(n, k) for n, k, _ in native], where
    for (n, _, s), (_, _, v) in zip(stub, native):
        if v is not Ellipsis:  # PyO3 shows some defaults (Some("iso")) as `...`
            assert s == v, f"{where}: default of {n}: stub {s!r}, module {v!r}"


def test_stub_signatures_match_the_module():
    tree = stub_tree()
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    public = {n for n in dir(_articheck) if not n.startswith("_")}
    assert public == set(functions) | set(classes), "stub and module name different things"
    for name, node in functions.items():
        same(params(node.args), signature(getattr(_articheck, name)), name)
    for name, node in classes.items():
        cls = getattr(_articheck, name)
        for m in (n for n in node.body if isinstance(n, ast.FunctionDef)):
            same(params(m.args), signature(getattr(cls, m.name)), f"{name}.{m.name}")


def test_public_api_is_documented():
    for name in articheck.__all__:
        obj = getattr(articheck, name)
        assert inspect.getdoc(obj), f"articheck.{name} has no docstring"
        if inspect.isclass(obj):
            for attr, member in vars(obj).items():
                if not attr.startswith("_") and (inspect.isfunction(member) or isinstance(member, property)):
                    assert inspect.getdoc(member), f"articheck.{name}.{attr} has no docstring"
    for name in ("check", "load", "calibrate", "compare", "render", "explain"):
        assert inspect.getdoc(getattr(_articheck, name)), f"_articheck.{name} has no docstring"


def test_keywords_mirror_the_cli_flags(cli):
    """Every keyword of check() is a flag of `articheck check` (sweep=False is --no-sweep)."""
    helptext = subprocess.run([str(cli), "check", "--help"], capture_output=True, text=True).stdout
    flags = set(re.findall(r"--([a-z][a-z-]*)", helptext))
    for p in inspect.signature(articheck.check).parameters.values():
        if p.kind is inspect.Parameter.KEYWORD_ONLY:
            flag = {"sweep": "no-sweep", "packages": "package"}.get(p.name, p.name.replace("_", "-"))
            assert flag in flags, f"check(..., {p.name}=) has no CLI flag --{flag}"


def test_readme_example_runs(tmp_path):
    readme = (REPO / "README.md").read_text()
    section = readme.split("## Python", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert 5 <= len(code.strip().splitlines()) <= 12, "the README example should stay short"
    p = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=600,
                       env={**os.environ, "PYTHONPATH": ""})
    assert p.returncode == 0, p.stderr
    assert "lid_past_contact" in p.stdout
