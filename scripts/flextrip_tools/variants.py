"""Variants of the FMU's mechanism model file: the packaged `resources/mccb.toml` with a chosen set of
flexible bodies, unpacked next to the FMU's binary so that fmpy instantiates it like the original (the
FMU reads its model file from the resource location at instantiation).

`flexible_bodies(pkg)` lists the bodies the file makes flexible; `only_flexible(fmu, keep)` returns a
Package whose model file keeps only the bodies in `keep` (and the bimetal, which is a flexible
cantilever in every variant) flexible. The FMI parameter `flexible` still applies on top: false makes
every body but the bimetal rigid, whatever the file says."""
from __future__ import annotations

import pathlib
import re
import shutil
import tempfile
import tomllib

from fmpy import extract

from .instance import Package

MODEL = pathlib.Path("resources") / "mccb.toml"
ALWAYS_FLEXIBLE = "bimetal"


def flexible_bodies(pkg: Package) -> list[str]:
    """Names of the flex bodies switched flexible in the package's model file, in file order."""
    model = tomllib.loads((pathlib.Path(pkg.unzipdir) / MODEL).read_text())
    return [b["name"] for b in model.get("flex_bodies", []) if b.get("flexible", True)]


def _switched(text: str, keep: set[str]) -> str:
    """The model file text with `flexible = true` turned false in every [[flex_bodies]] block whose
    name is not in `keep` (a line edit, so comments and layout stay; checked by parsing it back)."""
    out, body = [], None
    for line in text.split("\n"):
        if line.startswith("["):
            body = None
        m = re.match(r'name\s*=\s*"([^"]+)"', line)
        if m:
            body = m.group(1)
        if body is not None and body not in keep and re.match(r"flexible\s*=\s*true\b", line):
            line = re.sub(r"flexible\s*=\s*true", "flexible = false", line, count=1)
        out.append(line)
    return "\n".join(out)


def only_flexible(fmu: str | pathlib.Path, keep: set[str], workdir: str | pathlib.Path | None = None) -> Package:
    """A Package of `fmu` whose model file has only `keep` (plus the bimetal) flexible. The unpacked
    copy lives in `workdir` (a new temporary directory when None; removed by `discard`)."""
    keep = set(keep) | {ALWAYS_FLEXIBLE}
    root = pathlib.Path(workdir or tempfile.mkdtemp(prefix="flextrip-variant-"))
    try:
        unzipdir = extract(str(fmu), unzipdir=str(root))
        path = pathlib.Path(unzipdir) / MODEL
        original = tomllib.loads(path.read_text())
        flexible = {b["name"] for b in original.get("flex_bodies", []) if b.get("flexible", True)}
        unknown = keep - flexible
        if unknown:
            raise ValueError(f"{MODEL} has no flexible body {', '.join(sorted(unknown))} "
                             f"(flexible: {', '.join(sorted(flexible))})")
        text = _switched(path.read_text(), keep)
        got = {b["name"] for b in tomllib.loads(text).get("flex_bodies", []) if b.get("flexible", True)}
        if got != keep:
            raise ValueError(f"editing {MODEL} left {sorted(got)} flexible instead of {sorted(keep)}")
        path.write_text(text)
    except Exception:
        shutil.rmtree(root, ignore_errors=True)
        raise
    return Package(fmu, unzipdir=unzipdir)


def discard(pkg: Package) -> None:
    """Removes the unpacked copy of a variant made by `only_flexible`."""
    shutil.rmtree(pkg.unzipdir, ignore_errors=True)
