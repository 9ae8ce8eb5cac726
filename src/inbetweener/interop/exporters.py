"""The exporters ``inbetweener export`` chooses from by the output's name: one registered unit each.

An :class:`Exporter` names a format, the endings of its files, and ``export(scene, output,
tolerance) -> (report, note)``: it writes the file (atomically) and returns what became of each
track — rows ``(object, track, how, keys, worst error)`` — and a line to print after it.  Adding an
export format is one module that calls :func:`register`.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from ..fileio import write_atomic


@dataclass(frozen=True)
class Exporter:
    name: str
    endings: tuple[str, ...]  # matched against the end of the file name, longest first (.blend.json before .json)
    export: Callable
    doc: str = ""


EXPORTERS: list[Exporter] = []


def register(exporter: Exporter) -> Exporter:
    EXPORTERS.append(exporter)
    return exporter


def endings() -> list[str]:
    return [e for x in EXPORTERS for e in x.endings]


def exporter_for(output: str) -> Exporter:
    """The exporter whose ending the output's name has (the longest match), or a located error."""
    name = str(output).lower()
    found = sorted(((e, x) for x in EXPORTERS for e in x.endings if name.endswith(e)), key=lambda m: -len(m[0]))
    if not found:
        suffix = Path(output).suffix or "(none)"
        listed = ", ".join(f"{e} ({x.name})" for x in EXPORTERS for e in x.endings)
        raise InputError(f"unsupported export {suffix!r}: {listed}", "output")
    return found[0][1]


def _gltf(scene, output, tolerance):
    from .gltf_export import export_gltf

    report = export_gltf(scene, output, tolerance)
    rows = [
        (r.object, r.track, r.how, (r.keys_before, r.keys_after) if r.keys_after else r.keys_before, r.error)
        for r in report
    ]
    return rows, f"wrote {output}"


def _web(scene, output, tolerance):
    from .css import page, stylesheet

    make = page if Path(output).suffix.lower() == ".html" else stylesheet
    text, report = make(scene, tolerance)
    write_atomic(output, text)
    return report, f"wrote {output}"


def _lottie(scene, output, tolerance):
    from .lottie import export_lottie

    doc, report = export_lottie(scene, tolerance)
    write_atomic(output, json.dumps(doc, separators=(",", ":")) + "\n")
    return report, f"wrote {output} (Lottie {doc['v']})"


def _blender(scene, output, tolerance):
    from .blender_export import export_blender

    doc, report = export_blender(scene, tolerance)
    write_atomic(output, json.dumps(doc) + "\n")
    loader = Path(__file__).parent / "blender_load.py"
    return report, f"wrote {output}; in Blender: blender -b --python {loader} -- {output} -o scene.blend"


for _exporter in (
    Exporter("glTF 2.0 nodes", (".glb", ".gltf"), _gltf),
    Exporter("Blender F-curves, for interop/blender_load.py", (".blend.json",), _blender),
    Exporter("a page with Web Animations", (".html",), _web),
    Exporter("CSS @keyframes", (".css",), _web),
    Exporter("Lottie", (".json",), _lottie),
):
    register(_exporter)
