"""The installed package: typed (py.typed and stubs matching the runtime), documented,
and the wheel rather than the source tree."""

import ast
import inspect
import pathlib

import islets
from islets import _native

PKG = pathlib.Path(islets.__file__).parent


def stub_names(name):
    tree = ast.parse((PKG / name).read_text())
    out = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out.add(node.target.id)
        elif isinstance(node, ast.ImportFrom):
            out.update(a.asname or a.name for a in node.names if a.asname)
    return out


def test_is_the_installed_wheel():
    assert "site-packages" in str(PKG), PKG
    assert (PKG / "py.typed").exists()


def test_native_stub_matches_the_extension():
    runtime = {n for n in dir(_native) if not n.startswith("__")}
    assert stub_names("_native.pyi") == runtime


def test_package_stub_matches_the_module():
    public = set(islets.__all__) | {"__version__"}
    assert public <= stub_names("__init__.pyi")


def test_public_api_is_documented():
    for name in islets.__all__:
        obj = getattr(islets, name)
        if callable(obj):
            assert inspect.getdoc(obj), name
    for name in ("summary", "to_shapely", "to_geopandas", "interpolate", "contours"):
        assert inspect.getdoc(getattr(islets.Mesh, name)), name
    for name in ("triangulate", "interpolate", "contours", "min_angle_deg"):
        assert getattr(_native, name).__doc__, name
