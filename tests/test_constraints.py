"""constraints.txt pins exactly what README line 2 installs, and this environment is the pinned one.

scripts/setup.sh installs the package with its test, window, web and plots extras under ``-c constraints.txt``,
so a new release on the registry cannot change what the suite runs with. The pins go stale when
pyproject.toml gains, drops or narrows a dependency, or when the environment was installed without
them; each test below names what to do: run ``sh scripts/pin.sh`` (on purpose), then the suite.
"""

from __future__ import annotations

import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import NormalizedName, canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parent.parent
EXTRAS = ("test", "window", "web", "plots")  # what scripts/setup.sh and scripts/pin.sh install
REPIN = "re-pin on purpose with `sh scripts/pin.sh`, then run the suite"
PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==(\S+)$")


def _pins() -> dict[NormalizedName, Version]:
    pins: dict[NormalizedName, Version] = {}
    for number, line in enumerate((ROOT / "constraints.txt").read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        match = PIN.match(line.strip())
        assert match, f"constraints.txt:{number}: {line!r} is not NAME==VERSION"
        name = canonicalize_name(match[1])
        assert name not in pins, f"constraints.txt:{number}: {match[1]} is pinned twice"
        pins[name] = Version(match[2])
    return pins


def _edges() -> list[tuple[str, Requirement]]:
    """Every requirement (who asks, what) reachable from the package with EXTRAS, through the
    installed distributions' own metadata, markers evaluated for this interpreter."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    todo = [("pyproject.toml", Requirement(r)) for r in project["dependencies"]]
    todo += [(f"pyproject.toml [{extra}]", Requirement(r)) for extra in EXTRAS
             for r in project["optional-dependencies"][extra]]
    edges: list[tuple[str, Requirement]] = []
    seen: set[tuple[NormalizedName, str]] = set()
    while todo:
        who, req = todo.pop()
        if req.marker is not None and not req.marker.evaluate({"extra": ""}):
            continue
        edges.append((who, req))
        name = canonicalize_name(req.name)
        for extra in ("", *sorted(req.extras)):
            if (name, extra) in seen:
                continue
            seen.add((name, extra))
            try:
                requires = metadata.requires(req.name) or []
            except metadata.PackageNotFoundError:
                continue  # test_environment_is_the_pinned_one names it
            for text in requires:
                sub = Requirement(text)
                if sub.marker is None or sub.marker.evaluate({"extra": extra}):
                    todo.append((req.name, Requirement(str(sub).split(";")[0])))
    return edges


def test_every_dependency_is_pinned():
    pins = _pins()
    missing = sorted({canonicalize_name(req.name) for _, req in _edges()} - set(pins))
    assert not missing, f"not in constraints.txt: {', '.join(missing)}; {REPIN}"


def test_no_pin_is_left_over():
    needed = {canonicalize_name(req.name) for _, req in _edges()}
    extra = sorted(set(_pins()) - needed)
    assert not extra, f"constraints.txt pins what nothing requires any more: {', '.join(extra)}; {REPIN}"


def test_pins_satisfy_every_declared_range():
    pins = _pins()
    outside = [f"{who} asks {req}, pinned {pins[canonicalize_name(req.name)]}" for who, req in _edges()
               if canonicalize_name(req.name) in pins
               and not req.specifier.contains(pins[canonicalize_name(req.name)], prereleases=True)]
    assert not outside, "; ".join(outside) + f"; {REPIN}"


def test_environment_is_the_pinned_one():
    if Path(sys.prefix).resolve() != (ROOT / ".venv").resolve():
        pytest.skip("not README line 2's .venv: another environment may hold other versions")
    wrong = []
    for name, version in _pins().items():
        try:
            installed = Version(metadata.version(name))
        except metadata.PackageNotFoundError:
            wrong.append(f"{name} is not installed")
            continue
        if installed != version:
            wrong.append(f"{name} {installed} installed, {version} pinned")
    assert not wrong, "; ".join(wrong) + "; run `sh scripts/setup.sh` (it installs the pins)"
